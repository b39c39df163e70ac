"""Each mode of the physical pen runs every task to its end, and the brief still holds.

Brush and contact keep every requirement (start and end pose, the area, the
lift on travel, the plane_name time, joint speed, tracking) and, with
contact, the force. With the surface jittered (the sphere's radius too),
force feedback finds its height on both surfaces; on the plane the camera
finds the sheet too, and everything holds again. No mode faults: those
checks include `finished` (no fault), and the external mode under
`policies.builtin`, a fixed surface offset and the convex ball in contact
finish without one too (the vertical and normal pens: tests/tasks/test_writing.py).
"""

import functools

import pytest

import robowriter_dmc
from robowriter_dmc import runner
from robowriter_dmc.control import policies
from robowriter_dmc.grading import checks
from robowriter_dmc.grading import report
from tests import inkmls
from tests import svgs
from tests.tasks import test_writing

_TEXT = {"plane_text": "Hi UR5e", "sphere_text": "Hi UR5e"}  # the *_name tasks: the fixed content
_DRAWING = dict(svg=svgs.TINY, height=svgs.TINY_HEIGHT_M)  # the *_drawing tasks: a small one
_HAND = dict(inkml=inkmls.TWO_LINES, height=inkmls.TWO_LINES_HEIGHT_M)  # *_handwriting: two lines
_MODES = {
    "brush": dict(pen="brush"),
    "contact": dict(contact=True),
    "jitter_contact": dict(contact=True, surface_jitter=True, random=11),
    "external": dict(controller="external"),
    # Raised 4 mm (the pen digs as deep, within the 5 mm allowed), toward the base and turned.
    "offset": dict(surface_offset=(0.02, -0.02, 0.004, -0.09)),
    "convex_jitter_contact": dict(convex=True, contact=True, surface_jitter=True, random=11),
    # The handwriting tasks at the writer's own pace: their default sample, whose tablet corners
    # took the elbow to 50 rad/s^2 before the replay's path was smoothed.
    "recorded": dict(timing="recorded"),
}
# A sphere's: toward the base and flatter (a larger radius), without a yaw (the bowl's far side
# then rises 3.5 mm into the planned strokes).
_SPHERE_OFFSET = (0.0, -0.02, 0.0, 0.0, 0.02)


@functools.lru_cache(maxsize=None)
def _finished(task_name, mode):
  kwargs = dict(_MODES[mode])
  if task_name in _TEXT:
    kwargs["text"] = _TEXT[task_name]
  if task_name.endswith("_drawing"):
    kwargs.update(_DRAWING)
  if task_name.endswith("_handwriting") and mode != "recorded":
    kwargs.update(_HAND)
  if mode == "jitter_contact" and task_name.startswith("plane"):
    kwargs["locate"] = "camera"
  if mode == "offset" and task_name.startswith("sphere"):
    kwargs["surface_offset"] = _SPHERE_OFFSET
  env = robowriter_dmc.load(task_name, task_kwargs=kwargs)
  runner.run_episode(env, policies.builtin(env) if mode == "external" else None)
  return env


@pytest.mark.parametrize("mode", ["brush", "contact"])
@pytest.mark.parametrize("task_name", robowriter_dmc.ALL_TASKS)
def test_every_requirement_holds(task_name, mode):
  env = _finished(task_name, mode)
  failed = [c for c in checks.check_episode(env.task, task_name) if not c.passed]
  assert not failed, failed
  figures = report.evaluate(env.task)
  assert figures.ink_coverage >= 0.98
  if mode == "contact":  # the worst writing sample within the +-30 % band too
    assert 0.7 <= figures.pen_down_pen_force_min_n <= figures.pen_down_pen_force_max_n <= 1.3


@pytest.mark.parametrize("task_name", robowriter_dmc.ALL_TASKS)
def test_a_jittered_surface_is_found_and_written_on(task_name):
  env = _finished(task_name, "jitter_contact")
  result = {c.name: c for c in checks.check_episode(env.task, task_name)}
  always = ("start_pose", "end_pose", "finished", "pen_lifted_on_travel", "joint_speed",
            "pen_force", "pen_on_surface")
  if task_name.startswith("plane"):  # the camera found the sheet: everything holds
    always = tuple(result)
  failed = [result[name] for name in always if not result[name].passed]
  assert not failed, failed
  assert env.task.surface_offset.dz_m != 0.0
  # The sphere's radius is drawn too (a plane's never): force feedback finds it re-curved.
  assert (env.task.surface_offset.dr_m != 0.0) == task_name.startswith("sphere")
  figures = report.evaluate(env.task)
  if task_name.startswith("plane"):
    assert figures.ink_coverage >= 0.98 and figures.ink_on_sheet_error_max_mm <= 2.0
  # Once the surface is found (the first stroke's seek aside), the force stays in its band.
  assert 0.7 <= figures.steady_pen_force_min_n and figures.steady_pen_force_max_n <= 1.3, (
      figures.steady_pen_force_min_n, figures.steady_pen_force_max_n)


@pytest.mark.parametrize("task_name, mode", [
    *((name, mode) for name in robowriter_dmc.ALL_TASKS for mode in ("external", "offset")),
    ("sphere_name", "convex_jitter_contact"), ("sphere_text", "convex_jitter_contact")])
def test_no_mode_faults(task_name, mode):
  env = _finished(task_name, mode)
  finished = {c.name: c for c in checks.check_episode(env.task, task_name)}["finished"]
  assert env.task.fault is None and finished.passed, env.task.fault
  assert any(env.task.surface_offset.as_tuple()) != (mode == "external")  # moved, or not


@pytest.mark.parametrize("task_name, mode", [
    *((name, mode) for name in robowriter_dmc.ALL_TASKS
      for mode in ("brush", "contact", "external", "offset")),
    ("plane_handwriting", "recorded"), ("sphere_handwriting", "recorded")])
def test_no_mode_jolts_the_joints(task_name, mode):
  # (Not with a jittered surface in contact: on the sphere a hop after a correction of 10 mm
  # or more is stretched past the nib's timing, 25.3 rad/s^2; docs/timing.md.)
  env = _finished(task_name, mode)
  accel = test_writing.joint_accel_max(env.task.tip_record())
  assert accel <= test_writing.JOINT_ACCEL_LIMIT_RADPS2, accel
