"""The course brief's requirements, checked from where the simulated pen tip really was.

Each check is a `Check`: what was measured, the limit, the unit and whether
it passed. `check_episode(task)` runs them all on a finished (or ended)
episode; a run passes when every check does.

| check | measured | passes when |
|---|---|---|
| start_pose | the first recorded joint angles' largest distance to the brief's start pose | <= 0.01 rad |
| end_pose | the last recorded joint angles' largest distance to it | <= 2 mrad |
| finished | the episode ended back at the start pose, not at its time limit or a fault | yes |
| ink_inside_area | the farthest any ink lies outside the writing area | <= 0 mm |
| pen_lifted_on_travel | the longest ink dragged sideways while the plan had the pen up | <= 1 mm |
| pen_on_surface | the tip's largest distance to the surface while the plan had the pen down | <= 1 mm (the ink's contact distance) |
| time_limit_180s | `plane_name` only: the simulated time back at the start pose | <= 180 s (the brief's limit) |
| joint_speed | the fastest joint, all episode | <= pi rad/s (the UR5e's limit) |
| tracking_rms, tracking_max | the tip's distance to the planned line while the pen is down (carried with the surface if it moved) | <= 0.3 mm RMS, <= 1 mm max |
| pen_force | with contact only: the contact force's RMS error from the setpoint while the pen is down | <= 30% of the setpoint |
"""

import dataclasses
from typing import Optional

import numpy as np

from robowriter_dmc import geometry
from robowriter_dmc.entities import ur5e
from robowriter_dmc.grading import report
from robowriter_dmc.tasks import ink as ink_lib

_START_POSE_RAD = 0.01
_END_POSE_RAD = 2e-3
_DRAG_MM = 1.0
_BRIEF_TIME_LIMIT_S = 180.0
_JOINT_SPEED_RADPS = np.pi
_TRACKING_RMS_MM = 0.3
_TRACKING_MAX_MM = 1.0
# With contact, the pen force's RMS error while writing, a fraction of the setpoint.
_FORCE_BAND = 0.3


@dataclasses.dataclass(frozen=True)
class Check:
  """One requirement: what was measured against what limit.

  Attributes:
    name: the requirement's short name.
    description: what it asks, in words.
    measured: the measured value (a float, or a bool for yes-or-no checks).
    limit: the limit it is held to (same type), or None for a yes-or-no check.
    unit: the unit of `measured` and `limit`.
    passed: whether the run meets it.
  """
  name: str
  description: str
  measured: object
  limit: Optional[object]
  unit: str
  passed: bool

  def as_dict(self):
    return dataclasses.asdict(self)


def check_episode(task, task_name=None, terminated=None):
  """Every requirement's `Check` for the episode the task has recorded.

  Args:
    task: a `WritingTask` after an episode.
    task_name: the suite's name of the task ("plane_name", ...); the
      brief's 180 s limit applies to "plane_name".
    terminated: whether the episode ended back at the start (True), at its
      time limit (False); None reads it from the record.

  Returns:
    A list of `Check`s.
  """
  record = task.tip_record()
  if not len(record["time"]):
    raise ValueError("the task has recorded no steps: run an episode first")
  figures = report.evaluate(task)
  joint_pos = record["joint_pos"]
  start_error = float(np.abs(joint_pos[0] - ur5e.START_POSE).max())
  end_error = float(np.abs(joint_pos[-1] - ur5e.START_POSE).max())
  if terminated is None:
    terminated = task.should_terminate_episode(None)
  finished = bool(terminated) and task.fault is None
  checks = [
      Check("start_pose", "starts at the brief's pose q = [0, -2.32, -1.38, -2.45, 1.57, 0]",
            start_error, _START_POSE_RAD, "rad", start_error <= _START_POSE_RAD),
      Check("end_pose", "ends back at that pose", end_error, _END_POSE_RAD, "rad",
            end_error <= _END_POSE_RAD),
      Check("finished", "ends back at the start pose and still, before the time limit, no fault"
            + (f" (fault: {task.fault})" if task.fault else ""), finished, None, "", finished),
  ]
  outside_mm = 1e3 * _farthest_outside(task)
  checks.append(Check("ink_inside_area", "all ink inside the writing area", outside_mm, 0.0, "mm",
                      outside_mm <= 0.0))
  drag_mm = 1e3 * _longest_drag(task, record)
  checks.append(Check("pen_lifted_on_travel", "the pen off the paper on every travel", drag_mm,
                      _DRAG_MM, "mm", drag_mm <= _DRAG_MM))
  surface_mm = figures["pen_down_surface_error_max_mm"]
  contact_mm = 1e3 * ink_lib.CONTACT_M
  checks.append(Check("pen_on_surface", "the pen on the surface while writing", surface_mm,
                      contact_mm, "mm", surface_mm <= contact_mm))
  if task_name == "plane_name":
    seconds = float(record["time"][-1])
    checks.append(Check("time_limit_180s", "the fixed content written within the brief's 180 s",
                        seconds, _BRIEF_TIME_LIMIT_S, "s",
                        finished and seconds <= _BRIEF_TIME_LIMIT_S))
  speed = figures["joint_speed_max_radps"]
  checks.append(Check("joint_speed", "every joint under the UR5e's pi rad/s", speed,
                      _JOINT_SPEED_RADPS, "rad/s", speed <= _JOINT_SPEED_RADPS))
  rms, worst = figures["pen_down_line_error_rms_mm"], figures["pen_down_line_error_max_mm"]
  checks.append(Check("tracking_rms", "the tip on the planned line while writing, RMS", rms,
                      _TRACKING_RMS_MM, "mm", rms <= _TRACKING_RMS_MM))
  checks.append(Check("tracking_max", "the tip on the planned line while writing, worst", worst,
                      _TRACKING_MAX_MM, "mm", worst <= _TRACKING_MAX_MM))
  if task.pen_force_setpoint_n is not None:
    setpoint = task.pen_force_setpoint_n
    error = figures["pen_down_pen_force_rms_error_n"]
    checks.append(Check("pen_force", f"the pen force near its {setpoint:g} N while writing, RMS",
                        error, _FORCE_BAND * setpoint, "N", error <= _FORCE_BAND * setpoint))
  return checks


def summary(checks):
  """The JSON-ready form: {"passed": all passed, "checks": [each as a dict]}."""
  return {"passed": all(c.passed for c in checks), "checks": [c.as_dict() for c in checks]}


def _farthest_outside(task):
  """How far (m) the farthest ink lies outside the writing area (on the sheet); 0 if none does."""
  ink = task.ink_polylines()
  if not ink:
    return 0.0
  xy = task.to_sheet_frame(np.concatenate(ink))[:, :2]
  area = task.area
  dx = np.maximum(np.maximum(area.x_min_m - xy[:, 0], xy[:, 0] - area.x_max_m), 0.0)
  dy = np.maximum(np.maximum(area.y_min_m - xy[:, 1], xy[:, 1] - area.y_max_m), 0.0)
  return float(np.hypot(dx, dy).max())


def _longest_drag(task, record):
  """The longest sideways path (m) the tip inked while the plan had the pen up.

  A descent inks its last millimetre and a lift its first, straight down
  and up: only the sideways part of a pen-up inked run counts.
  """
  tip = record["tip"]
  dragging = (record["ink_width"] > 0) & (record["pen_down"] < 0.5)
  longest = 0.0
  for start, stop in geometry.runs(dragging):
    sideways = np.diff(tip[start:stop, :2], axis=0)
    longest = max(longest, float(np.linalg.norm(sideways, axis=1).sum()))
  return longest
