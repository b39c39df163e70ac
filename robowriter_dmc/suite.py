"""The four writing tasks, in a tagged registry, and their registration in `dm_control.suite`.

    env = robowriter_dmc.load("sphere_text", task_kwargs={"text": "Hello"})

or, after `import robowriter_dmc`, `dm_control.suite.load("robowriter", "sphere_text", ...)`.
"""

import sys

from dm_control import composer
from dm_control.utils import containers
import numpy as np

from robowriter_dmc import layout as layout_lib
from robowriter_dmc import surfaces
from robowriter_dmc.tasks import writing

DOMAIN = "robowriter"
# The course brief's fixed content and test string.
DEFAULT_NAME = "李昂"
DEFAULT_PINYIN = "Li Ang"
DEFAULT_STUDENT_ID = "2025531120"
DEFAULT_TEXT = "Hello World, UR5e!"
_WRITE_HEIGHT_M = 0.10
_DEFAULT_TIME_LIMIT_S = 300.0

SUITE = containers.TaggedTasks()


def _environment(task, random, time_limit, environment_kwargs):
  if not time_limit > task.minimum_time_limit_s():
    raise ValueError(f"time_limit={time_limit} s is too short: this plan takes "
                     f"{task.minimum_time_limit_s():.1f} s; pass a larger time_limit")
  return composer.Environment(task, time_limit=time_limit, random_state=random,
                              strip_singleton_obs_buffer_dim=True, **(environment_kwargs or {}))


def _sphere(radius, convex):
  area = layout_lib.WritingArea()
  return surfaces.Sphere.through((*area.centre, _WRITE_HEIGHT_M), radius_m=radius, convex=convex)


def _name_text(name, pinyin, student_id):
  lines = [str(line) for line in (name, pinyin, student_id)]
  if not any(line.strip() for line in lines):
    raise ValueError("name, pinyin and student_id are all empty: nothing to write")
  return "\n".join(lines)


# Every task takes these keywords as well as its own (all optional):
#   random: seed or numpy RandomState; time_limit: seconds of simulated time;
#   environment_kwargs: for composer.Environment; and the settings below.
_SETTINGS = {
    "timing": "the timing policy: 'blended' (look-ahead, the default) or 'minjerk'",
    "pen": "'vertical' (the default) or 'normal' (along the surface normal)",
    "font": "the Latin font: 'hershey:futural' (the default), 'hershey:NAME' or 'grid'",
    "height": "cap height in metres (default: as large as fits, at most 0.06)",
    "wrap": "break lines at spaces to fit the area (default False)",
    "damping": "the IK's damped-least-squares lambda (default 0.1)",
}
# ...and the timing policy's parameters by short name.
_TIMING_PARAMS = ("pen_speed", "pen_accel", "travel_speed", "travel_accel", "junction_deviation",
                  "corner_tolerance", "sharp_corner", "path_smoothing", "curvature_window",
                  "travel_corner",
                  "smoothing", "min_move")


def _build(text, surface, random, time_limit, environment_kwargs, settings):
  unknown = sorted(set(settings) - set(_SETTINGS) - set(_TIMING_PARAMS))
  if unknown:
    raise ValueError(f"unknown task_kwargs {unknown}; the tasks take {sorted(_SETTINGS)}, "
                     f"the timing parameters {list(_TIMING_PARAMS)}, and random, time_limit, "
                     "environment_kwargs")
  timing_params = {k: settings.pop(k) for k in _TIMING_PARAMS if k in settings}
  if "height" in settings:
    settings["height_m"] = settings.pop("height")
  task = writing.WritingTask(text, surface, timing_params=timing_params, **settings)
  return _environment(task, random, time_limit, environment_kwargs)


@SUITE.add("plane", "name")
def plane_name(name=DEFAULT_NAME, pinyin=DEFAULT_PINYIN, student_id=DEFAULT_STUDENT_ID,
               random=None, time_limit=_DEFAULT_TIME_LIMIT_S, environment_kwargs=None,
               **settings):
  """The fixed content (Chinese name, pinyin, student ID) on the table."""
  return _build(_name_text(name, pinyin, student_id), surfaces.Plane(_WRITE_HEIGHT_M), random,
                time_limit, environment_kwargs, settings)


@SUITE.add("plane", "text")
def plane_text(text=DEFAULT_TEXT, random=None, time_limit=_DEFAULT_TIME_LIMIT_S,
               environment_kwargs=None, **settings):
  """Any text on the table."""
  return _build(text, surfaces.Plane(_WRITE_HEIGHT_M), random, time_limit, environment_kwargs,
                settings)


@SUITE.add("sphere", "name")
def sphere_name(name=DEFAULT_NAME, pinyin=DEFAULT_PINYIN, student_id=DEFAULT_STUDENT_ID,
                radius=1.3, convex=False, random=None, time_limit=_DEFAULT_TIME_LIMIT_S,
                environment_kwargs=None, **settings):
  """The fixed content on a sphere (the inside of a bowl, or a ball with `convex=True`)."""
  return _build(_name_text(name, pinyin, student_id), _sphere(radius, convex), random,
                time_limit, environment_kwargs, settings)


@SUITE.add("sphere", "text")
def sphere_text(text=DEFAULT_TEXT, radius=1.3, convex=False, random=None,
                time_limit=_DEFAULT_TIME_LIMIT_S, environment_kwargs=None, **settings):
  """Any text on a sphere."""
  return _build(text, _sphere(radius, convex), random, time_limit, environment_kwargs, settings)


ALL_TASKS = tuple(SUITE.keys())


def load(task_name, task_kwargs=None, environment_kwargs=None):
  """Returns the environment of one of `ALL_TASKS`.

  Args:
    task_name: "plane_name", "plane_text", "sphere_name" or "sphere_text".
    task_kwargs: keyword arguments of the task constructor (see each).
    environment_kwargs: keyword arguments for `composer.Environment`.

  Raises:
    ValueError: for an unknown task name, or arguments the task rejects.
  """
  if task_name not in SUITE:
    raise ValueError(f"unknown task {task_name!r}; the tasks are {', '.join(ALL_TASKS)}")
  kwargs = dict(task_kwargs or {})
  if environment_kwargs is not None:
    kwargs["environment_kwargs"] = environment_kwargs
  return SUITE[task_name](**kwargs)


def register_with_dm_control():
  """Adds the "robowriter" domain to `dm_control.suite`.

  dm_control has no public hook for new domains: its suite finds domains
  among its own modules (those with a `SUITE`) at import time and derives
  its task lists from them. We add this module to that table and rebuild
  the lists the same way, so `suite.load`, `ALL_TASKS` and
  `TASKS_BY_DOMAIN` see the four tasks.
  """
  from dm_control import suite as dm_suite  # pylint: disable=g-import-not-at-top
  dm_suite._DOMAINS[DOMAIN] = sys.modules[__name__]  # pylint: disable=protected-access
  dm_suite.ALL_TASKS = dm_suite._get_tasks(tag=None)  # pylint: disable=protected-access
  dm_suite.TASKS_BY_DOMAIN = dm_suite._get_tasks_by_domain(dm_suite.ALL_TASKS)  # pylint: disable=protected-access
  dm_suite.EXTRA = tuple(sorted(set(dm_suite.ALL_TASKS) - set(dm_suite.BENCHMARKING)))
  dm_suite.REWARD_VIZ = tuple(sorted(set(dm_suite.ALL_TASKS) - set(dm_suite.NO_REWARD_VIZ)))
