"""What every whole episode on a surface must show: it ended well, and it wrote as text must."""

import functools

import robowriter_dmc
from robowriter_dmc import runner
from robowriter_dmc.control import policies
from robowriter_dmc.grading import checks
from robowriter_dmc.grading import report


def assert_written_as_text(env, run, figures):
  """The episode ended without a fault, every check of its report passed, and its ink kept
  text's bounds: 0.3 mm RMS and 1 mm worst off the line, 0.5 mm off the surface, 99% of the plan.
  """
  assert run.terminated and run.fault is None
  grade = checks.check_episode(env.task, "plane_text", run.terminated, figures=figures)
  assert all(c.passed for c in grade), [c for c in grade if not c.passed]
  assert figures.pen_down_line_error_rms_mm < 0.3 and figures.pen_down_line_error_max_mm < 1.0
  assert figures.pen_down_surface_error_max_mm < 0.5 and figures.ink_coverage >= 0.99


@functools.lru_cache(maxsize=None)
def _episode(controller, pen, task_items):
  pen_kwargs = dict(contact=True) if pen == "contact" else dict(pen=pen)
  env = robowriter_dmc.load("plane_text", task_kwargs=dict(
      dict(task_items), controller=controller, **pen_kwargs))
  run = runner.run_episode(env, policies.builtin(env) if controller == "external" else None)
  return env, run, report.evaluate(env.task, wall_time_s=run.wall_s)


def episode(controller="builtin", pen="vertical", **task_kwargs):
  """One whole `plane_text` episode, its run and its figures, each case run once per session.

  Args:
    controller: "builtin", or "external" stepped by `policies.builtin`.
    pen: a pen mode, or "contact" for the sprung nib.
    **task_kwargs: the task's other options (hashable values).
  """
  return _episode(controller, pen, tuple(sorted(task_kwargs.items())))
