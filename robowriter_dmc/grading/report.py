"""Grading figures for a writing episode, measured from the simulated pen tip.

Everything here reads the task's per-step record (where the tip really was),
never the plan's wishes, except to say how far the tip was from it.
`evaluate(task)` measures every figure of an episode once, into `Figures`:
the report's figures and the ones only the checks (`grading.checks`) judge.
"""

import dataclasses
from typing import Optional

import numpy as np
from scipy import spatial

from robowriter_dmc.planning import geometry
from robowriter_dmc.planning.surfaces import projection
from robowriter_dmc.robots import ur5e


def distance_to_polylines(points, polylines):
  """(N,) distance from each point to the nearest segment of any polyline.

  A k-d tree over the vertices finds each point's nearest vertex; the exact
  distance is then the smaller one to the two segments that meet there. This
  is exact when vertices are spaced closer than the distances measured (the
  plan's 0.5 mm samples against sub-millimetre errors).
  """
  points = np.atleast_2d(points)
  vertices = np.concatenate(polylines)
  owner = np.concatenate([np.full(len(p), i) for i, p in enumerate(polylines)])
  _, nearest = spatial.cKDTree(vertices).query(points)
  best = np.linalg.norm(points - vertices[nearest], axis=1)
  for offset in (-1, 1):
    other = np.clip(nearest + offset, 0, len(vertices) - 1)
    same = owner[other] == owner[nearest]
    a, b = vertices[np.minimum(nearest, other)], vertices[np.maximum(nearest, other)]
    ab = b - a
    t = np.clip(np.einsum("ij,ij->i", points - a, ab) / np.maximum((ab**2).sum(1), 1e-30), 0, 1)
    d = np.linalg.norm(points - (a + t[:, None] * ab), axis=1)
    best = np.where(same, np.minimum(best, d), best)
  return best


def _joint_accel_max(record, mask):
  """Largest joint acceleration (rad/s^2) over the masked steps, from the recorded speeds."""
  if len(record["time"]) < 2:
    return 0.0
  accel = np.diff(record["joint_vel"], axis=0) / np.diff(record["time"])[:, None]
  return float(np.abs(accel[mask[1:]]).max(initial=0.0))


# A point of a planned stroke is covered if ink lies this close (the pen's line is 0.5 mm).
COVERED_M = 5e-4


def ink_coverage(expected, ink):
  """The fraction of the expected strokes' points (0.5 mm apart) with ink within `COVERED_M`."""
  if not expected:
    return 1.0
  points = np.concatenate(expected)
  if not ink:
    return 0.0
  return float(np.mean(distance_to_polylines(points, ink) <= COVERED_M))


# Steady writing: a stroke's samples this far from its start and its end.
_STEADY_S = 0.05

# The figures measured only with a pen force setpoint (a contact run), and only with a wall-clock
# time: the report leaves out the group it has not.
_PEN_FORCE = ("pen_force_setpoint_n",
              "pen_down_pen_force_mean_n", "pen_down_pen_force_rms_error_n",
              "pen_down_pen_force_min_n", "pen_down_pen_force_max_n",
              "steady_pen_force_mean_n", "steady_pen_force_rms_error_n",
              "steady_pen_force_min_n", "steady_pen_force_max_n")
_WALL = ("wall_time_s", "real_time_factor")
# A drawing's pen-up travel, in the order drawn and in its file's order: only a drawing has them.
_DRAWING = ("pen_up_travel_m", "pen_up_travel_s", "file_order_pen_up_travel_m",
            "file_order_pen_up_travel_s", "file_order_plan_duration_s")
# A recorded hand's strokes, those with their times and their force, and how much slower than
# recorded they were replayed: only a hand has them.
_HANDWRITING = ("hand_strokes", "hand_timed_strokes", "hand_pressed_strokes",
                "replay_time_scale")
# The checks' own figures: the report has them as their checks' `measured`, not among its figures.
_CHECKS_ONLY = ("start_pose_error_rad", "ink_outside_area_mm", "travel_drag_max_mm")


@dataclasses.dataclass(frozen=True)
class Figures:
  """The figures of one episode, measured from where the simulated tip was.

  `to_json()` gives the report's figures, in this order. "Pen down" is while
  the plan has the pen down; a tip's distance to the surface is positive
  above it.

  Attributes:
    text: what was written ("" for a drawing).
    controller: the task's controller ("builtin" or "external").
    fault: why the episode ended early (`str(task.fault)`), or None.
    simulated_time_s: the simulated time at the last step (0 for none).
    plan_duration_s: the plan's duration.
    steps: control steps recorded.
    pen_down_surface_error_rms_mm, pen_down_surface_error_max_mm: the tip's
      distance to the surface while the pen is down (a brush's: only above it).
    surface_offset: (dx, dy, dz, yaw[, dr]) the surface lies moved from the
      plan's, m and rad.
    pen_down_above_surface_max_mm, pen_down_below_surface_max_mm: the tip's
      farthest above and below the surface while the pen is down.
    ink_coverage: the fraction of the expected strokes' points with ink
      within `COVERED_M`.
    ink_on_sheet_error_max_mm: the ink's largest distance, on the sheet, to
      the planned strokes; None without ink.
    pen_down_line_error_rms_mm, pen_down_line_error_max_mm: where the tool
      meets the surface against the expected strokes, while the pen is down.
    joint_speed_max_radps, pen_down_joint_speed_max_radps: the fastest joint,
      all episode and while the pen is down.
    pen_down_joint_accel_max_radps2: the largest joint acceleration while
      the pen is down.
    ink_polylines, planned_strokes: inked runs, and the plan's strokes.
    ink_length_m, planned_length_m: their lengths.
    ink_inside_area: whether all ink lies inside the writing area.
    ink_min_base_distance_m: the ink's nearest horizontal distance to the
      arm's base (the world's origin); None without ink.
    end_pose_error_rad: the last joint angles' largest distance to the
      start pose; None for no steps.
    pen_force_setpoint_n: the pen force held with contact, or None (and so
      are the pen force figures).
    pen_down_pen_force_mean_n, pen_down_pen_force_rms_error_n,
      pen_down_pen_force_min_n, pen_down_pen_force_max_n: the contact force
      over the pen-down samples.
    steady_pen_force_mean_n, steady_pen_force_rms_error_n,
      steady_pen_force_min_n, steady_pen_force_max_n: the same over the
      steady ones (`_STEADY_S` from each stroke's start and end left out).
    wall_time_s: the wall-clock time the episode took, or None if not measured.
    real_time_factor: simulated over wall-clock time (None for no wall time).
    pen_up_travel_m, pen_up_travel_s: a drawing's planned pen-up travel
      (each lift, hop and descent: `plan.Plan.pen_up_travel`), metres and
      seconds, in the order drawn (vpype's, `drawing.ordered`); None for
      text. Planned, not measured: what the order costs.
    file_order_pen_up_travel_m, file_order_pen_up_travel_s,
      file_order_plan_duration_s: the same, and the whole plan's duration,
      had the strokes been drawn in the file's own order (planned, not
      drawn).
    hand_strokes, hand_timed_strokes, hand_pressed_strokes: a recorded
      hand's strokes, and how many of them have their recorded times and
      force; None for text or a drawing.
    replay_time_scale: how many times slower than recorded the hand was
      written (timing "recorded": one factor K for every timed stroke,
      the smallest that keeps the arm's limits); None without a replay.
    start_pose_error_rad: the first joint angles' largest distance to the
      start pose; None for no steps. A check's own figure, not in `to_json()`.
    ink_outside_area_mm: how far the farthest ink lies outside the writing
      area on the sheet, 0 if none does. A check's own.
    travel_drag_max_mm: the longest sideways path the tip inked while the
      plan had the pen up. A check's own.
  """
  text: str
  controller: str
  fault: Optional[str]
  simulated_time_s: float
  plan_duration_s: float
  steps: int
  pen_down_surface_error_rms_mm: float
  pen_down_surface_error_max_mm: float
  surface_offset: tuple
  pen_down_above_surface_max_mm: float
  pen_down_below_surface_max_mm: float
  ink_coverage: float
  ink_on_sheet_error_max_mm: Optional[float]
  pen_down_line_error_rms_mm: float
  pen_down_line_error_max_mm: float
  joint_speed_max_radps: float
  pen_down_joint_speed_max_radps: float
  pen_down_joint_accel_max_radps2: float
  ink_polylines: int
  planned_strokes: int
  ink_length_m: float
  planned_length_m: float
  ink_inside_area: bool
  ink_min_base_distance_m: Optional[float]
  end_pose_error_rad: Optional[float]
  pen_force_setpoint_n: Optional[float] = None
  pen_down_pen_force_mean_n: Optional[float] = None
  pen_down_pen_force_rms_error_n: Optional[float] = None
  pen_down_pen_force_min_n: Optional[float] = None
  pen_down_pen_force_max_n: Optional[float] = None
  steady_pen_force_mean_n: Optional[float] = None
  steady_pen_force_rms_error_n: Optional[float] = None
  steady_pen_force_min_n: Optional[float] = None
  steady_pen_force_max_n: Optional[float] = None
  wall_time_s: Optional[float] = None
  real_time_factor: Optional[float] = None
  pen_up_travel_m: Optional[float] = None
  pen_up_travel_s: Optional[float] = None
  file_order_pen_up_travel_m: Optional[float] = None
  file_order_pen_up_travel_s: Optional[float] = None
  file_order_plan_duration_s: Optional[float] = None
  hand_strokes: Optional[int] = None
  hand_timed_strokes: Optional[int] = None
  hand_pressed_strokes: Optional[int] = None
  replay_time_scale: Optional[float] = None
  start_pose_error_rad: Optional[float] = None
  ink_outside_area_mm: Optional[float] = None
  travel_drag_max_mm: Optional[float] = None

  def to_json(self):
    """The report's figures, a JSON-ready dict: not the checks' own, nor a group not measured."""
    left_out = set(_CHECKS_ONLY)
    if self.pen_force_setpoint_n is None:
      left_out.update(_PEN_FORCE)
    if self.wall_time_s is None:
      left_out.update(_WALL)
    if self.pen_up_travel_m is None:
      left_out.update(_DRAWING)
    if self.hand_strokes is None:
      left_out.update(_HANDWRITING)
    data = {field.name: getattr(self, field.name) for field in dataclasses.fields(self)
            if field.name not in left_out}
    data["surface_offset"] = list(self.surface_offset)
    return data

  @classmethod
  def from_json(cls, data):
    """The figures of a report read back (`to_json()`'s or a whole report's); the checks' own None.

    Raises:
      KeyError: a figure every report has is missing.
    """
    optional = {*_PEN_FORCE, *_WALL, *_DRAWING, *_HANDWRITING, *_CHECKS_ONLY}
    values = {field.name: data.get(field.name) if field.name in optional else data[field.name]
              for field in dataclasses.fields(cls)}
    return cls(**dict(values, surface_offset=tuple(values["surface_offset"])))


def _pen_force_figures(record, setpoint_n):
  """The contact force while writing, N, by `Figures` attribute: all pen-down samples, and steady.

  Steady leaves out the first and last `_STEADY_S` of each stroke, where the
  nib lands and lifts.
  """
  pen_down = record["pen_down"] > 0.5
  time = record["time"]
  steady = np.zeros_like(pen_down)
  for start, stop in geometry.runs(pen_down):
    run = time[start:stop]
    steady[start:stop] = (run >= run[0] + _STEADY_S) & (run <= run[-1] - _STEADY_S)
  figures = {"pen_force_setpoint_n": setpoint_n}
  for name, mask in (("pen_down", pen_down), ("steady", steady)):
    force = record["pen_force"][mask]
    if not len(force):
      force = np.zeros(1)
    figures[f"{name}_pen_force_mean_n"] = float(force.mean())
    figures[f"{name}_pen_force_rms_error_n"] = float(np.sqrt(np.mean((force - setpoint_n)**2)))
    figures[f"{name}_pen_force_min_n"] = float(force.min())
    figures[f"{name}_pen_force_max_n"] = float(force.max())
  return figures


def hand_words(figures):
  """A recorded hand's strokes, their times and force, and its replay, in words (one line)."""
  words = (f"{figures.hand_strokes} strokes, {figures.hand_timed_strokes} with their recorded "
           f"times and {figures.hand_pressed_strokes} with their pen force")
  if figures.replay_time_scale is not None:
    words += f"; replayed {figures.replay_time_scale:.2f} times slower than written"
  return words


def travel_words(figures):
  """A drawing's pen-up travel, as drawn and in its file's order, in words (one line)."""
  return (f"pen-up travel {figures.pen_up_travel_m:.2f} m in {figures.pen_up_travel_s:.1f} s "
          f"(in the file's order {figures.file_order_pen_up_travel_m:.2f} m in "
          f"{figures.file_order_pen_up_travel_s:.1f} s; the whole plan "
          f"{figures.plan_duration_s:.1f} s against {figures.file_order_plan_duration_s:.1f} s)")


def _travel_figures(task):
  """A drawing's pen-up travel in the order drawn and in its file's, by `Figures` attribute."""
  drawn, planned = task.plan.pen_up_travel(), task.file_order_plan()
  file_order = planned.pen_up_travel()
  return dict(pen_up_travel_m=drawn.length_m, pen_up_travel_s=drawn.duration_s,
              file_order_pen_up_travel_m=file_order.length_m,
              file_order_pen_up_travel_s=file_order.duration_s,
              file_order_plan_duration_s=planned.duration_s)


def _rms_mm(errors_m):
  """RMS in millimetres; 0 for no samples (an episode that ended before writing)."""
  return 1e3 * float(np.sqrt(np.mean(errors_m**2))) if len(errors_m) else 0.0


def _pose_error_rad(joint_pos):
  """The joint angles' largest distance to the brief's start pose, rad."""
  return float(np.abs(joint_pos - ur5e.START_POSE).max())


def _farthest_outside_m(area, ink_xy):
  """How far (m) the farthest of the (N, 2) ink points lies outside `area`; 0 if none does."""
  if not len(ink_xy):
    return 0.0
  dx = np.maximum(np.maximum(area.x_min_m - ink_xy[:, 0], ink_xy[:, 0] - area.x_max_m), 0.0)
  dy = np.maximum(np.maximum(area.y_min_m - ink_xy[:, 1], ink_xy[:, 1] - area.y_max_m), 0.0)
  return float(np.hypot(dx, dy).max())


def _longest_drag_m(record, surface):
  """The longest sideways path (m) the tip inked while the plan had the pen up.

  A descent inks its last millimetre and a lift its first, straight down
  and up (along the surface's projection): only the sideways part of a
  pen-up inked run counts, across the projection.
  """
  tip = record["tip"]
  dragging = (record["ink_width"] > 0) & (record["pen_down"] < 0.5)
  longest = 0.0
  for start, stop in geometry.runs(dragging):
    sideways = np.diff(projection.layout_points(surface, tip[start:stop]), axis=0)
    longest = max(longest, float(np.linalg.norm(sideways, axis=1).sum()))
  return longest


def evaluate(task, wall_time_s=None):
  """The figures of one finished (or running) episode.

  Args:
    task: a `WritingTask` after (part of) an episode.
    wall_time_s: the wall-clock time the episode took, if measured.

  Returns:
    Its `Figures`.
  """
  record = task.tip_record()
  steps = len(record["time"])
  pen_down = record["pen_down"] > 0.5
  tip = record["tip"][pen_down]
  distance = record["surface_distance"][pen_down]
  surface_error = np.abs(distance)
  if task.pen_mode == "brush":  # pressed in by design: only lifting off is an error
    surface_error = np.maximum(distance, 0.0)
  tip = task.tool_points(tip, distance)  # the line is where the tool meets the surface
  # Where the ink belongs: the plan carried with the surface (the plan itself if it has not moved).
  expected = task.expected_polylines()
  line_error = distance_to_polylines(tip, expected) if len(tip) else np.zeros(0)
  ink = task.ink_polylines()
  ink_points = np.concatenate(ink) if ink else np.zeros((0, 3))
  ink_on_sheet = task.on_layout(ink_points)  # seen from above (along the projection), on the sheet
  planned = task.plan_polylines()
  planned_on_sheet = [projection.layout_points(task.surface, p) for p in planned]  # planned there
  sim_time = float(record["time"][-1]) if steps else 0.0
  extra = {}
  if task.pen_force_setpoint_n is not None:
    extra.update(_pen_force_figures(record, task.pen_force_setpoint_n))
  if wall_time_s is not None:
    extra.update(wall_time_s=float(wall_time_s),
                 real_time_factor=sim_time / wall_time_s if wall_time_s > 0 else None)
  if task.file_order_plan() is not None:
    extra.update(_travel_figures(task))
  if hasattr(task.drawing, "recording"):
    extra.update(hand_strokes=len(task.layout.strokes),
                 hand_timed_strokes=task.drawing.timed_strokes,
                 hand_pressed_strokes=task.drawing.pressed_strokes,
                 replay_time_scale=task.replay_time_scale)
  return Figures(
      text=task.text,
      controller=task.controller,
      fault=None if task.fault is None else str(task.fault),
      simulated_time_s=sim_time,
      plan_duration_s=task.plan.duration_s,
      steps=int(steps),
      pen_down_surface_error_rms_mm=_rms_mm(surface_error),
      pen_down_surface_error_max_mm=1e3 * float(surface_error.max(initial=0.0)),
      surface_offset=task.surface_offset.as_tuple(),
      pen_down_above_surface_max_mm=1e3 * max(0.0, float(distance.max(initial=0.0))),
      pen_down_below_surface_max_mm=1e3 * max(0.0, -float(distance.min(initial=0.0))),
      ink_coverage=ink_coverage(expected, ink),
      # From where it belongs (a descent's ink, 1 mm up, is where it belongs).
      ink_on_sheet_error_max_mm=(1e3 * float(distance_to_polylines(
          ink_on_sheet, planned_on_sheet).max()) if len(ink_points) else None),
      pen_down_line_error_rms_mm=_rms_mm(line_error),
      pen_down_line_error_max_mm=1e3 * float(line_error.max(initial=0.0)),
      joint_speed_max_radps=float(np.abs(record["joint_vel"]).max(initial=0.0)),
      pen_down_joint_speed_max_radps=float(np.abs(record["joint_vel"][pen_down]).max(initial=0.0)),
      pen_down_joint_accel_max_radps2=_joint_accel_max(record, pen_down),
      ink_polylines=len(ink),
      planned_strokes=len(planned),
      ink_length_m=float(sum(geometry.polyline_length(p) for p in ink)),
      planned_length_m=float(sum(geometry.polyline_length(p) for p in planned)),
      ink_inside_area=bool(task.area.contains(ink_on_sheet).all()),
      ink_min_base_distance_m=(float(np.linalg.norm(ink_points[:, :2], axis=1).min())
                               if len(ink_points) else None),
      end_pose_error_rad=_pose_error_rad(record["joint_pos"][-1]) if steps else None,
      start_pose_error_rad=_pose_error_rad(record["joint_pos"][0]) if steps else None,
      ink_outside_area_mm=1e3 * _farthest_outside_m(task.area, ink_on_sheet),
      travel_drag_max_mm=1e3 * _longest_drag_m(record, task.surface),
      **extra)
