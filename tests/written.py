"""What every whole episode on a surface must show: it ended well, and it wrote as text must."""

from robowriter_dmc.grading import checks


def assert_written_as_text(env, run, figures):
  """The episode ended without a fault, every check of its report passed, and its ink kept
  text's bounds: 0.3 mm RMS and 1 mm worst off the line, 0.5 mm off the surface, 99% of the plan.
  """
  assert run.terminated and run.fault is None
  grade = checks.check_episode(env.task, "plane_text", run.terminated, figures=figures)
  assert all(c.passed for c in grade), [c for c in grade if not c.passed]
  assert figures.pen_down_line_error_rms_mm < 0.3 and figures.pen_down_line_error_max_mm < 1.0
  assert figures.pen_down_surface_error_max_mm < 0.5 and figures.ink_coverage >= 0.99
