"""The episode as a timeline of moves, and the planner that makes it from a layout.

A `Plan` is a sequence of moves played back to back: `JointMove`s (the
approach from and the return to the start pose, in joint space) and
`PathMove`s (the pen tip along a polyline in space, pen down while writing,
pen up while travelling). `Plan.at(t)` gives the target at any time.
"""

import dataclasses
from typing import Optional

import numpy as np

from robowriter_dmc import geometry
from robowriter_dmc import timing as timing_lib

@dataclasses.dataclass(frozen=True)
class PlanSample:
  """What the plan asks for at one instant.

  Exactly one of `tip_pos` (Cartesian moves) and `joint_pos` (joint moves) is set.

  Attributes:
    pen_down: whether the pen should be writing.
    tip_pos, tip_vel: pen-tip target (m) and its velocity (m/s), or None.
    joint_pos, joint_vel: joint target (rad) and velocity (rad/s), or None.
  """
  pen_down: bool
  tip_pos: Optional[np.ndarray] = None
  tip_vel: Optional[np.ndarray] = None
  joint_pos: Optional[np.ndarray] = None
  joint_vel: Optional[np.ndarray] = None


@dataclasses.dataclass(frozen=True, eq=False)
class PathMove:
  """The pen tip along an (N, 3) polyline, paced by a time law."""
  points: np.ndarray
  law: timing_lib.MinJerk  # or any law with `duration_s` and `at(t) -> (s, ds/dt)`
  pen_down: bool

  def __post_init__(self):
    object.__setattr__(self, "_arc", geometry.cumulative_length(self.points))

  @property
  def duration_s(self):
    return self.law.duration_s

  @property
  def start(self):
    return self.points[0]

  @property
  def end(self):
    return self.points[-1]

  def at(self, t):
    s, speed = self.law.at(t)
    arc = self._arc
    i = int(np.clip(np.searchsorted(arc, s, side="right") - 1, 0, len(arc) - 2))
    span = arc[i + 1] - arc[i]
    direction = (self.points[i + 1] - self.points[i]) / span if span > 0 else np.zeros(3)
    position = self.points[i] + direction * (s - arc[i])
    return PlanSample(pen_down=self.pen_down, tip_pos=position, tip_vel=direction * speed)


@dataclasses.dataclass(frozen=True, eq=False)
class JointMove:
  """Rest-to-rest minimum-jerk motion between two joint configurations."""
  q_start: np.ndarray
  q_end: np.ndarray
  duration_s: float

  def at(self, t):
    u, du, _ = timing_lib.minjerk(t / self.duration_s)
    delta = np.asarray(self.q_end) - np.asarray(self.q_start)
    return PlanSample(pen_down=False, joint_pos=self.q_start + u * delta,
                      joint_vel=delta * du / self.duration_s)


class Plan:
  """Moves played back to back from t = 0."""

  def __init__(self, moves):
    if not moves:
      raise ValueError("a plan needs at least one move")
    self.moves = tuple(moves)
    durations = [m.duration_s for m in self.moves]
    self._starts = np.concatenate([[0.0], np.cumsum(durations)])
    self.duration_s = float(self._starts[-1])

  def move_index(self, t):
    """Index of the move under way at time t (the last one after the end)."""
    return int(np.clip(np.searchsorted(self._starts, t, side="right") - 1, 0, len(self.moves) - 1))

  def at(self, t):
    """The `PlanSample` at time t (seconds); holds the last target after the end."""
    k = self.move_index(t)
    return self.moves[k].at(t - self._starts[k])

  def pen_down_polylines(self):
    """The planned pen-down paths, one (N, 3) array per stroke."""
    polylines, current = [], []
    for move in self.moves:
      if isinstance(move, PathMove) and move.pen_down:
        current.append(move.points if not current else move.points[1:])
      elif current:
        polylines.append(np.concatenate(current))
        current = []
    if current:
      polylines.append(np.concatenate(current))
    return polylines


def _path_move(points, timing, pen_down):
  return PathMove(points=points, law=timing.law(geometry.polyline_length(points), pen_down),
                  pen_down=pen_down)


def plan_strokes(layout, surface, timing=None, lift_m=0.05, step_m=0.0005):
  """Plans the pen-tip moves that write a layout on a surface.

  Each segment is sampled every `step_m` in the plane and then projected onto
  the surface (so the path follows a curved surface instead of cutting
  chords through it). Between strokes the pen lifts `lift_m` straight up,
  travels at that height above the surface and comes straight down.

  Args:
    layout: a `layout.Layout`.
    surface: a surface from `surfaces`.
    timing: a `timing.MinJerkTiming`; its defaults if None.
    lift_m: pen-up height above the surface, metres.
    step_m: sampling step along every path, metres.

  Returns:
    The `PathMove`s from above the first stroke's start to above the last
    stroke's end.
  """
  timing = timing or timing_lib.MinJerkTiming()
  if not lift_m > 0 or not step_m > 0:
    raise ValueError(f"lift_m and step_m must be positive, got {lift_m}, {step_m}")
  up = np.array([0.0, 0.0, lift_m])
  moves, previous_xy = [], None
  for stroke in layout.strokes:
    start_xy = stroke.segments[0][0]
    if previous_xy is not None:
      travel = geometry.resample(np.stack([previous_xy, start_xy]), step_m)
      moves.append(_path_move(surface.project(travel) + up, timing, pen_down=False))
    start = surface.project(start_xy)[0]
    moves.append(_path_move(geometry.resample(np.stack([start + up, start]), step_m),
                            timing, pen_down=False))
    for segment in stroke.segments:
      moves.append(_path_move(surface.project(geometry.sample_segment(segment, step_m)),
                              timing, pen_down=True))
    previous_xy = stroke.segments[-1][-1]
    end = surface.project(previous_xy)[0]
    moves.append(_path_move(geometry.resample(np.stack([end, end + up]), step_m),
                            timing, pen_down=False))
  return moves
