"""The writing tasks, in a tagged registry, and their registration in `dm_control.suite`.

    env = robowriter_dmc.load("sphere_text", task_kwargs={"text": "Hello"})

or, after `import robowriter_dmc`, `dm_control.suite.load("robowriter", "sphere_text", ...)`.

As dm_control's `manipulation` tasks are, each task is made by small
factories that hand `tasks.writing.WritingTask` its parts: the arena, the
arm, the writing tool (a pen or a brush on the flange, and how it meets the
surface), and the prop that carries the written surface (a desk with its
sheet, or a spherical cap). What each task takes is `options.OPTIONS`: a
task's keyword arguments are checked there into one `settings.TaskSettings`
before anything is built.
"""

import collections.abc  # noqa: F401  dm_control.utils.containers uses it without importing it
import sys
import typing

from dm_control.utils import containers

from robowriter_dmc import checked
from robowriter_dmc import dm_control_compat
from robowriter_dmc import options
from robowriter_dmc import settings as settings_lib
from robowriter_dmc.entities import arena as arena_lib
from robowriter_dmc.entities import bottle
from robowriter_dmc.entities import mesh_prop
from robowriter_dmc.entities import pen as pen_lib
from robowriter_dmc.entities import sphere_cap
from robowriter_dmc.entities import table
from robowriter_dmc.entities import trough
from robowriter_dmc.entities import ur5e as ur5e_entity
from robowriter_dmc.planning import layout as layout_lib
from robowriter_dmc.planning import offset as offset_lib
from robowriter_dmc.planning import surfaces
from robowriter_dmc.tasks import environment
from robowriter_dmc.tasks import tools
from robowriter_dmc.tasks import writing

DOMAIN = "robowriter"
_WRITE_HEIGHT_M = 0.10
# The paper or the cap reaches this far beyond the writing area, m.
_SHEET_BORDER_M = 0.02
# dm_control.suite's tag for tasks that do not colour the scene by reward.
_NO_REWARD_VIZ = "no_reward_visualization"
# composer.Environment's keywords, and the suite's flat_observation. Not its
# deprecated n_sub_steps: the controller is tuned to one 2 ms physics step a step.
_ENVIRONMENT_KWARGS = ("flat_observation", "raise_exception_on_physics_error",
                       "strip_singleton_obs_buffer_dim", "max_reset_attempts",
                       "recompile_mjcf_every_episode", "fixed_initial_state",
                       "delayed_observation_padding", "legacy_step")

SUITE = containers.TaggedTasks()


# -- The parts -----------------------------------------------------------------


def _sheet_bounds(area):
  """(x_min, y_min, x_max, y_max) of the paper or cap that takes ink, m: the area and a border."""
  b = _SHEET_BORDER_M
  return area.x_min_m - b, area.y_min_m - b, area.x_max_m + b, area.y_max_m + b


def _writing_tool(settings):
  """The pen or brush on the flange, and how it meets the surface."""
  if settings.contact:
    return tools.SprungNib(pen_lib.Pen(sprung=True), settings.pen_force_n)
  if settings.pen == "brush":
    return tools.Brush(pen_lib.Pen())
  return tools.Ballpoint(pen_lib.Pen())


def _name_text(settings, area):
  """The *_name tasks' content: their three lines, and no drawing."""
  lines = (settings.name, settings.pinyin, settings.student_id)
  if not any(line.strip() for line in lines):
    raise ValueError("name, pinyin and student_id are all empty: nothing to write")
  return "\n".join(lines), None


def _text(settings, area):
  """The *_text tasks' content: the text, and no drawing."""
  return settings.text, None


def _drawing(settings, area):
  """The *_drawing tasks' content: no text, and the SVG read onto the area."""
  from robowriter_dmc.planning import svg  # vpype loads with the drawing tasks only (0.5 s)
  return "", svg.read(settings.svg or svg.DEFAULT_PATH, area, settings.height_m,
                      settings.width_m)


def _handwriting(settings, area):
  """The *_handwriting tasks' content: no text, and the recorded hand placed on the area."""
  from robowriter_dmc.planning import handwriting
  from robowriter_dmc.planning.handwriting import placed
  recording = handwriting.read(settings.inkml or handwriting.sample_path(
      handwriting.DEFAULT_SAMPLE))
  return "", placed.place(recording, area, settings.height_m, settings.width_m)


def _environment(task, random, time_limit, environment_kwargs):
  """The task's environment, after its time limit and environment keywords are checked."""
  needed = task.minimum_time_limit_s()
  if time_limit is None:
    time_limit = needed
  else:
    time_limit = checked.real("time_limit", time_limit, 0.0, None, low_inclusive=False, unit="s")
    if time_limit < needed:
      raise ValueError(f"time_limit={time_limit} s is too short: this plan takes "
                       f"{task.plan.duration_s:.1f} s and {needed:.1f} s with time to settle; "
                       "pass a larger time_limit, or None for that")
  kwargs = dict(strip_singleton_obs_buffer_dim=True,
                # Physics errors end the episode (task.fault says why) instead of raising.
                raise_exception_on_physics_error=False,
                # The model does not change between episodes: compile it once.
                recompile_mjcf_every_episode=False)
  kwargs.update(environment_kwargs)
  return environment.WritingEnvironment(task, time_limit=time_limit, random_state=random,
                                        **kwargs)


def _checked_environment_kwargs(environment_kwargs):
  if environment_kwargs is None:
    return {}
  if not isinstance(environment_kwargs, dict):
    raise ValueError(f"environment_kwargs takes a dict or None, got {environment_kwargs!r}")
  unknown = sorted(set(environment_kwargs) - set(_ENVIRONMENT_KWARGS))
  if unknown:
    raise ValueError(f"unknown environment_kwargs {unknown}; the environment takes "
                     f"{list(_ENVIRONMENT_KWARGS)} (time_limit and random are task_kwargs)")
  result = dict(environment_kwargs)
  for key, value in result.items():
    if key == "max_reset_attempts":
      result[key] = int(checked.real(key, value, 1, 100))
    elif key != "delayed_observation_padding":  # composer checks its enum itself
      result[key] = checked.flag(key, value)
  return result


class _Surface(typing.NamedTuple):
  """What a surface's factory makes: the surface, the prop that carries it, its jitter, its area."""
  surface: object  # a `surfaces.Plane`, `Sphere`, `Cylinder` or `MeshSurface`
  prop: object  # an `entities.surface_prop.SurfaceProp`
  jitter_bounds: tuple  # `surface_jitter`'s bounds (dx, dy, dz, yaw, dr), m and rad
  area: layout_lib.WritingArea  # where the ink goes, on the layout plane


def _desk(settings):
  """The plane: the desk with its sheet, whose top face it is."""
  area = layout_lib.WritingArea()
  surface = surfaces.Plane(_WRITE_HEIGHT_M)
  return _Surface(surface, table.Table(surface.height_m, _sheet_bounds(area),
                                       contact=settings.contact), offset_lib.PLANE_JITTER, area)


def _sphere_cap(settings):
  """The sphere through the writing area's centre, and the cap that carries it."""
  area = layout_lib.WritingArea()
  surface = surfaces.Sphere.through((*area.centre, _WRITE_HEIGHT_M), radius_m=settings.radius_m,
                                    convex=settings.convex)
  return _Surface(surface, sphere_cap.SphereCap(surface, _sheet_bounds(area),
                                                contact=settings.contact),
                  offset_lib.SPHERE_JITTER, area)


def _projection(settings):
  """The `surfaces.Projection` along `project_along`, or None for the surface's own."""
  return surfaces.Projection(settings.project_along) if settings.project_along else None


def _bottle(settings):
  """The cylinder lying on the desk at the writing area's centre (or a mug standing beyond it),
  and its label's area; its inside (convex=False), a trough lying there."""
  if settings.contact and settings.axis == "z" and settings.pen == "normal":
    raise ValueError("contact=True with pen='normal' on a standing mug (axis='z') is not built "
                     "yet: the nib drags 1.8 mm on the hops (pen_lifted_on_travel); the level "
                     "pen (pen='vertical') holds its force there, or the mug is written "
                     "kinematically")
  entity = bottle if settings.convex else trough
  surface = entity.resting_on(_WRITE_HEIGHT_M, layout_lib.WritingArea().centre,
                              radius_m=settings.radius_m, axis=settings.axis,
                              length_m=settings.length_m, position=settings.position,
                              projection=_projection(settings))
  area = entity.label_area(surface, settings.pen)
  prop = (bottle.Bottle if settings.convex else trough.Trough)(
      surface, bottle.label_bounds(area), _WRITE_HEIGHT_M, contact=settings.contact)
  return _Surface(surface, prop, offset_lib.CYLINDER_JITTER, area)


def _mesh(settings):
  """The mesh standing on the desk under the writing area's centre (or beyond it, written
  level), and its label's area: the largest part of it the pen can write."""
  projection = _projection(settings) or surfaces.DOWN
  surface = mesh_prop.resting_on(settings.mesh, _WRITE_HEIGHT_M, layout_lib.WritingArea().centre,
                                 scale=settings.mesh_scale, yaw_rad=settings.mesh_yaw_rad,
                                 position=settings.position, projection=projection)
  area = mesh_prop.label_area(surface, settings.pen, _WRITE_HEIGHT_M)
  return _Surface(surface, mesh_prop.MeshProp(surface, mesh_prop.label_bounds(area),
                                              _WRITE_HEIGHT_M, contact=settings.contact),
                  offset_lib.MESH_JITTER, area)


_SURFACE_PARTS = {options.PLANE: _desk, options.SPHERE: _sphere_cap, options.CYLINDER: _bottle,
                  options.MESH_SURFACE: _mesh}


def _tags(task_name):
  return tuple(tag for tag in SUITE.tags() if task_name in SUITE.tagged(tag))


def _writing(task_name, content_of, random, time_limit, environment_kwargs, task_options):
  """A task's environment: its options checked, its parts made and handed to the task."""
  random = checked.seed(random)
  environment_kwargs = _checked_environment_kwargs(environment_kwargs)
  settings = settings_lib.check(task_name, _tags(task_name), task_options)
  surface = _SURFACE_PARTS[settings.surface](settings)
  area = surface.area
  text, drawing = content_of(settings, area)
  task = writing.WritingTask(text, surface.surface, settings, area=area,
                             arena=arena_lib.WritingArena(), arm=ur5e_entity.UR5e(),
                             prop=surface.prop, tool=_writing_tool(settings),
                             jitter_bounds=surface.jitter_bounds, drawing=drawing)
  return _environment(task, random, time_limit, environment_kwargs)


@SUITE.add(options.PLANE, options.NAME, _NO_REWARD_VIZ)
def plane_name(random=None, time_limit=None, environment_kwargs=None, **task_options):
  """The fixed content (Chinese name, pinyin, student ID) on the table."""
  return _writing("plane_name", _name_text, random, time_limit, environment_kwargs,
                  task_options)


@SUITE.add(options.PLANE, options.TEXT_TASKS, _NO_REWARD_VIZ)
def plane_text(random=None, time_limit=None, environment_kwargs=None, **task_options):
  """Any text on the table."""
  return _writing("plane_text", _text, random, time_limit, environment_kwargs,
                  task_options)


@SUITE.add(options.SPHERE, options.NAME, _NO_REWARD_VIZ)
def sphere_name(random=None, time_limit=None, environment_kwargs=None, **task_options):
  """The fixed content on a sphere (the inside of a bowl, or a ball with `convex=True`)."""
  return _writing("sphere_name", _name_text, random, time_limit,
                  environment_kwargs, task_options)


@SUITE.add(options.SPHERE, options.TEXT_TASKS, _NO_REWARD_VIZ)
def sphere_text(random=None, time_limit=None, environment_kwargs=None, **task_options):
  """Any text on a sphere."""
  return _writing("sphere_text", _text, random, time_limit, environment_kwargs,
                  task_options)


@SUITE.add(options.PLANE, options.DRAWING, _NO_REWARD_VIZ)
def plane_drawing(random=None, time_limit=None, environment_kwargs=None, **task_options):
  """A drawing (SVG) on the table."""
  return _writing("plane_drawing", _drawing, random, time_limit, environment_kwargs,
                  task_options)


@SUITE.add(options.SPHERE, options.DRAWING, _NO_REWARD_VIZ)
def sphere_drawing(random=None, time_limit=None, environment_kwargs=None, **task_options):
  """A drawing (SVG) on a sphere."""
  return _writing("sphere_drawing", _drawing, random, time_limit,
                  environment_kwargs, task_options)


@SUITE.add(options.PLANE, options.HANDWRITING, _NO_REWARD_VIZ)
def plane_handwriting(random=None, time_limit=None, environment_kwargs=None, **task_options):
  """A recorded hand (InkML) on the table."""
  return _writing("plane_handwriting", _handwriting, random, time_limit,
                  environment_kwargs, task_options)


@SUITE.add(options.SPHERE, options.HANDWRITING, _NO_REWARD_VIZ)
def sphere_handwriting(random=None, time_limit=None, environment_kwargs=None, **task_options):
  """A recorded hand (InkML) on a sphere."""
  return _writing("sphere_handwriting", _handwriting, random, time_limit,
                  environment_kwargs, task_options)


# Each task's docstring lists what it takes: `help(suite.sphere_text)`.
for _name, _function in SUITE.items():
  _function.__doc__ += "\n\nTask options (all optional):\n  " + options.help_text(
      _tags(_name)).replace("\n", "\n  ")

ALL_TASKS = tuple(SUITE.keys())


def load(task_name, task_kwargs=None, environment_kwargs=None):
  """Returns the environment of one of `ALL_TASKS`.

  Args:
    task_name: one of `ALL_TASKS`: "plane_name", "plane_text",
      "plane_drawing", "plane_handwriting", "sphere_name", "sphere_text",
      "sphere_drawing" or "sphere_handwriting".
    task_kwargs: the task's options (`options.help_text`, or the task's own
      docstring, lists them) and `random`, `time_limit`.
    environment_kwargs: keyword arguments for `composer.Environment`.

  Raises:
    ValueError: for an unknown task name, or arguments the task rejects.
  """
  if task_name not in SUITE:
    raise ValueError(f"unknown task {task_name!r}; the tasks are {', '.join(ALL_TASKS)}")
  if task_kwargs is not None and not isinstance(task_kwargs, dict):
    raise ValueError(f"task_kwargs takes a dict or None, got {task_kwargs!r}")
  kwargs = dict(task_kwargs or {})
  if environment_kwargs is not None:
    kwargs["environment_kwargs"] = environment_kwargs
  return SUITE[task_name](**kwargs)


def register_with_dm_control():
  """Adds the "robowriter" domain to `dm_control.suite`.

  dm_control has no public hook for new domains (see
  `dm_control_compat.register_suite_domain`), so `suite.load`, `ALL_TASKS`
  and `TASKS_BY_DOMAIN` see the tasks after this.
  """
  dm_control_compat.register_suite_domain(DOMAIN, sys.modules[__name__], _NO_REWARD_VIZ)
