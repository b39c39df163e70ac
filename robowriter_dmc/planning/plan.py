"""The episode as a timeline of moves, and the planner that makes it from a layout.

A `Plan` is a sequence of moves played back to back: `JointMove`s (the
approach from and the return to the start pose, in joint space) and
`PathMove`s (the pen tip along a polyline in space, pen down while writing,
pen up while travelling). `Plan.at(t)` gives the target at any time.
"""

import bisect
import dataclasses
import math
from typing import NamedTuple
from typing import Optional

import numpy as np

from robowriter_dmc.planning import geometry
from robowriter_dmc.planning import lookahead
from robowriter_dmc.planning import recorded_timing
from robowriter_dmc.planning import timing as timing_lib
from robowriter_dmc.planning.surfaces import projection

# The timing policies a task can be asked for by name (task_kwarg `timing`).
TIMINGS = {"blended": lookahead.BlendedTiming, "minjerk": timing_lib.MinJerkTiming,
           "recorded": recorded_timing.RecordedTiming}
# The timing policies' fields that are not task options.
_NOT_OPTIONS = ("joint_rates", "joint_speed_radps", "travel_joint_speed_radps",
                "joint_accel_radps2", "landing_speed_mps", "landing_height_m", "time_scale")


def make_timing(name, **params):
  """The timing policy `name` with some parameters set by short names.

  A short name is a field's name without its unit: `pen_speed` sets
  `pen_speed_mps`.

  Raises:
    ValueError: for an unknown policy or a parameter it does not have.
  """
  if name not in TIMINGS:
    raise ValueError(f"timing must be one of {tuple(TIMINGS)}, got {name!r}")
  policy = TIMINGS[name]
  fields = [f.name for f in dataclasses.fields(policy) if f.name not in _NOT_OPTIONS]
  settings = {}
  for key, value in params.items():
    matches = [f for f in fields if f == key or f.rsplit("_", 1)[0] == key]
    if not matches:
      short = sorted({f.rsplit("_", 1)[0] for f in fields})
      raise ValueError(f"{key!r} is not a parameter of {name!r} timing; it takes {short}")
    settings[matches[0]] = value
  return policy(**settings)

@dataclasses.dataclass(slots=True)  # made every control step: no frozen-init overhead
class PlanSample:
  """What the plan asks for at one instant.

  Exactly one of `tip_pos` (Cartesian moves) and `joint_pos` (joint moves) is set.

  Attributes:
    pen_down: whether the pen should be writing.
    tip_pos, tip_vel: pen-tip target (m) and its velocity (m/s), or None.
    joint_pos, joint_vel: joint target (rad) and velocity (rad/s), or None.
    joint_acc: the joints' acceleration (rad/s^2) over the step under way: a
      joint move's, or the one a Cartesian move's timing planned for the arm
      along it (`lookahead.BlendedTiming` with the arm's joint rates); None
      if the plan has none.
  """
  pen_down: bool
  tip_pos: Optional[np.ndarray] = None
  tip_vel: Optional[np.ndarray] = None
  joint_pos: Optional[np.ndarray] = None
  joint_vel: Optional[np.ndarray] = None
  joint_acc: Optional[np.ndarray] = None


@dataclasses.dataclass(frozen=True, eq=False)
class PathMove:
  """The pen tip along an (N, 3) polyline, paced by a time law.

  The position moves along the polyline's chords; the velocity's direction
  turns smoothly between the tangents at the vertices, so a finely sampled
  curve gives a velocity without a kink at every vertex. `force`, if given,
  is a recorded pen force (0 to 1) at each point (`force_at`).
  """
  points: np.ndarray
  law: timing_lib.MinJerk  # or any law with `duration_s` and `at(t) -> (s, ds/dt)`
  pen_down: bool
  force: Optional[np.ndarray] = None

  def __post_init__(self):
    # Python lists: `at` runs every control step, on a handful of numbers.
    object.__setattr__(self, "_arc", geometry.cumulative_length(self.points).tolist())
    object.__setattr__(self, "_vertices", self.points.tolist())
    object.__setattr__(self, "_tangents", geometry.vertex_tangents(self.points).tolist())

  @property
  def duration_s(self):
    return self.law.duration_s

  @property
  def start(self):
    return self.points[0]

  @property
  def end(self):
    return self.points[-1]

  def force_at(self, t):
    """The recorded pen force (0 to 1) where the tip is at time t; None without one."""
    if self.force is None:
      return None
    return float(np.interp(self.law.at(t)[0], self._arc, self.force))

  def at(self, t):
    s, speed = self.law.at(t)
    arc = self._arc
    i = min(max(bisect.bisect_right(arc, s) - 1, 0), len(arc) - 2)
    span = arc[i + 1] - arc[i]
    f = min(max((s - arc[i]) / span, 0.0), 1.0) if span > 0 else 0.0
    (x0, y0, z0), (x1, y1, z1) = self._vertices[i], self._vertices[i + 1]
    (u0, v0, w0), (u1, v1, w1) = self._tangents[i], self._tangents[i + 1]
    u, v, w = u0 + f * (u1 - u0), v0 + f * (v1 - v0), w0 + f * (w1 - w0)
    scale = speed / max(math.sqrt(u * u + v * v + w * w), 1e-12)
    planned = getattr(self.law, "joint_accel_at", None)
    return PlanSample(pen_down=self.pen_down,
                      tip_pos=np.array((x0 + f * (x1 - x0), y0 + f * (y1 - y0),
                                        z0 + f * (z1 - z0))),
                      tip_vel=np.array((u * scale, v * scale, w * scale)),
                      joint_acc=None if planned is None else planned(t))


@dataclasses.dataclass(frozen=True, eq=False)
class JointMove:
  """A straight line in joint space, rest to rest, paced by a time law over its length.

  The law runs over the largest joint's travel (rad), so its speed and
  acceleration limits bind the fastest joint.
  """
  q_start: np.ndarray
  q_end: np.ndarray
  law: object

  @property
  def duration_s(self):
    return self.law.duration_s

  def at(self, t):
    s, speed = self.law.at(t)
    delta = np.asarray(self.q_end) - np.asarray(self.q_start)
    span = max(self.law.length, 1e-12)
    return PlanSample(pen_down=False, joint_pos=self.q_start + (s / span) * delta,
                      joint_vel=delta * (speed / span),
                      joint_acc=delta * (self.law.accel(t) / span))


class Travel(NamedTuple):
  """The pen-up paths of a plan: each lift, hop between strokes and descent.

  Attributes:
    length_m: their length, metres.
    duration_s: the time they take, seconds.
  """
  length_m: float
  duration_s: float


class Plan:
  """Moves played back to back from t = 0.

  Args:
    moves: `PathMove`s and `JointMove`s.
    clock_s: if given, the samples at every multiple of it are computed
      once here, and `at` looks them up: the same numbers, read instead of
      computed on every control step.
  """

  def __init__(self, moves, clock_s=None):
    if not moves:
      raise ValueError("a plan needs at least one move")
    self.moves = tuple(moves)
    durations = [m.duration_s for m in self.moves]
    self._starts = np.concatenate([[0.0], np.cumsum(durations)]).tolist()
    self.duration_s = float(self._starts[-1])
    self._clock_s = clock_s
    self._table = self._tabulate(clock_s) if clock_s else None

  def _tabulate(self, clock_s):
    ticks = int(self.duration_s / clock_s) + 1
    table = dict(move=np.zeros(ticks, int), position=np.zeros((ticks, 3)),
                 velocity=np.zeros((ticks, 3)), cartesian=np.zeros(ticks, bool),
                 pen_down=np.zeros(ticks, bool), force=np.full(ticks, np.nan))
    joint_acc = [None] * ticks  # the Cartesian ticks' planned joint accelerations, if any
    # What `locate` returns at each tick, made once: at the joint moves' ticks their samples
    # (handed out, so read-only), at the Cartesian ones the table's rows (below).
    self._tick_samples = [None] * ticks
    for tick in range(ticks):
      k, sample = self._sample(tick * clock_s)
      table["move"][tick] = k
      if sample.tip_pos is None:
        for values in (sample.joint_pos, sample.joint_vel, sample.joint_acc):
          values.flags.writeable = False
        self._tick_samples[tick] = k, sample
      else:
        table["cartesian"][tick] = True
        table["position"][tick], table["velocity"][tick] = sample.tip_pos, sample.tip_vel
        table["pen_down"][tick] = sample.pen_down
        joint_acc[tick] = sample.joint_acc
        if self.moves[k].force is not None:
          table["force"][tick] = self.moves[k].force_at(tick * clock_s - self._starts[k])
    for column in table.values():
      column.flags.writeable = False  # `locate` hands out its rows: nobody may change them
    for tick in np.flatnonzero(table["cartesian"]).tolist():
      self._tick_samples[tick] = (int(table["move"][tick]), PlanSample(
          pen_down=bool(table["pen_down"][tick]), tip_pos=table["position"][tick],
          tip_vel=table["velocity"][tick], joint_acc=joint_acc[tick]))
    return table

  def move_index(self, t):
    """Index of the move under way at time t (the last one after the end)."""
    return min(max(bisect.bisect_right(self._starts, t) - 1, 0), len(self.moves) - 1)

  def at(self, t):
    """The `PlanSample` at time t (seconds); holds the last target after the end."""
    return self.locate(t)[1]

  def locate(self, t):
    """(index of the move under way, its `PlanSample`) at time t."""
    if self._table is not None:
      x = t / self._clock_s
      tick = int(round(x))
      if abs(x - tick) < 1e-6 and 0 <= tick < len(self._tick_samples):
        found = self._tick_samples[tick]
        if found is not None:
          return found
    return self._sample(t)

  def _sample(self, t):
    k = self.move_index(t)
    return k, self.moves[k].at(t - self._starts[k])

  def table(self):
    """The tabulated samples at every tick of `clock_s`, a dict of arrays (copies).

    Keys: move (index), position (m) and velocity (m/s) of the tip target,
    cartesian (a path move's tick), pen_down, and force (a recorded pen
    force, 0 to 1; NaN where the plan has none); (T,) or (T, 3).

    Raises:
      ValueError: if the plan was made without `clock_s`.
    """
    if self._table is None:
      raise ValueError("the plan was made without clock_s: it has no table")
    return {k: v.copy() for k, v in self._table.items()}

  def pen_up_travel(self):
    """The `Travel` of the pen-up path moves (not the approach and return in joint space)."""
    up = [m for m in self.moves if isinstance(m, PathMove) and not m.pen_down]
    return Travel(float(sum(geometry.polyline_length(m.points) for m in up)),
                  float(sum(m.duration_s for m in up)))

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


def plan_strokes(layout, surface, timing=None, lift_m=0.05, step_m=0.0005):
  """Plans the pen-tip moves that write a layout on a surface.

  Each segment is sampled every `step_m` in the plane and then projected onto
  the surface (so the path follows a curved surface instead of cutting
  chords through it). Between strokes the pen lifts `lift_m` straight up (or back
  along the surface's projection, `projection.lift_direction`),
  travels at that height above the surface and comes straight down. The
  timing policy paces these pieces: `timing.MinJerkTiming` one move per
  piece, each from rest to rest; `lookahead.BlendedTiming` one move per
  stroke and one per hop.

  Args:
    layout: a `layout.Layout`.
    surface: a surface from `surfaces`.
    timing: a timing policy (`moves(pieces, pen_down, step_m, surface)`);
      minimum jerk if None.
    lift_m: pen-up height above the surface, metres.
    step_m: sampling step along every path, metres.

  Returns:
    The `PathMove`s from above the first stroke's start to above the last
    stroke's end.
  """
  timing = timing or timing_lib.MinJerkTiming()
  if not lift_m > 0 or not step_m > 0:
    raise ValueError(f"lift_m and step_m must be positive, got {lift_m}, {step_m}")
  up = lift_m * projection.lift_direction(surface)  # straight up, or back along the projection

  def line(a, b):
    return geometry.resample(np.stack([a, b]), step_m)

  moves, previous_xy = [], None

  def add(pieces, pen_down, stroke=None):
    paced = timing.moves(pieces, pen_down, step_m, surface, stroke=stroke)
    forces = _forces(stroke, [points for points, _ in paced])
    for (points, law), force in zip(paced, forces):
      moves.append(PathMove(points=points, law=law, pen_down=pen_down, force=force))

  for stroke in layout.strokes:
    start_xy = stroke.segments[0][0]
    start = surface.project(start_xy)[0]
    hop = []
    if previous_xy is not None:
      end = surface.project(previous_xy)[0]
      hop += [line(end, end + up), surface.project(line(previous_xy, start_xy)) + up]
    add(hop + [line(start + up, start)], pen_down=False)
    add([surface.project(geometry.sample_segment(s, step_m)) for s in stroke.segments],
        pen_down=True, stroke=stroke)
    previous_xy = stroke.segments[-1][-1]
  end = surface.project(previous_xy)[0]
  add([line(end, end + up)], pen_down=False)
  return moves


def _forces(stroke, paths):
  """A recorded stroke's force at each point of the paths that write it, or a None for each.

  The force is the stroke's at the same fraction of its length: the timing
  may round a path's corners, which moves its points along it a little.
  """
  if stroke is None or stroke.force is None:
    return [None] * len(paths)
  vertices = np.array([s[0] for s in stroke.segments] + [stroke.segments[-1][-1]], dtype=float)
  along = geometry.cumulative_length(vertices)
  ends = np.cumsum([0.0] + [geometry.polyline_length(p) for p in paths])
  forces = []
  for start, path in zip(ends, paths):
    fraction = (start + geometry.cumulative_length(path)) / max(ends[-1], 1e-15)
    forces.append(np.interp(fraction * along[-1], along, stroke.force))
  return forces
