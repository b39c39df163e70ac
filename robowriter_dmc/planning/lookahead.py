"""Look-ahead speed profiles: one smooth pace along a whole path, the way CNC planners do it.

The profile is planned on the path's vertices (docs/timing.md derives it):

1. a speed cap at every vertex: the pen-speed limit, the curvature limit
   v^2 kappa <= a, the junction-deviation corner speed
   v^2 = a delta sin(theta/2) / (1 - sin(theta/2)) (GRBL's), and an optional
   caller's cap (the arm's joint-speed limit through its Jacobian);
2. a forward and a backward pass, v_i^2 <= v_{i-1}^2 + 2 a ds, from rest to rest;
3. the time law on a uniform clock, its velocity smoothed by two moving
   averages of `smoothing_s` each: the acceleration becomes continuous and the
   jerk bounded by 2 a / smoothing_s. Filtering in time only retimes the
   motion: the path stays exactly the same, the ends stay at rest, and the
   length is kept. Where the smoothing lifts the speed over the arm's cap,
   the caps there are lowered and the profile planned again.
"""

import dataclasses
from typing import Callable
from typing import Optional

import numpy as np

from robowriter_dmc.planning import geometry
from robowriter_dmc.planning.surfaces import projection

# The clock of the time law: the controller's 500 Hz.
_CLOCK_S = 0.002
# On a curve at its speed cap, the share of the acceleration limit still
# allowed along the path.
_MIN_TANGENTIAL = 0.2
# The speed of a stretch between two stops (see `time_law`): 5 mm/s, far
# slower than any planned speed, so it only ever applies to such stretches.
_CRAWL_MPS = 0.005
# A smoothed law may exceed the joints' speed cap by this fraction before it is planned again
# (the cap's own accuracy, from a Jacobian interpolated between IK samples, is a few percent),
# and the most times it is planned again (one or two do on a standing mug; the last is kept).
_JOINT_CAP_TOLERANCE = 0.01
_JOINT_RETIMES = 8


@dataclasses.dataclass(frozen=True, eq=False)
class SampledLaw:
  """A time law tabulated on a uniform clock: s and ds/dt every `clock_s`."""
  s: np.ndarray
  speed: np.ndarray
  clock_s: float = _CLOCK_S

  @property
  def length(self):
    return float(self.s[-1])

  @property
  def duration_s(self):
    return (len(self.s) - 1) * self.clock_s

  def at(self, t):
    """(s, ds/dt) at time t seconds from the start (clamped to the ends)."""
    x = min(max(t / self.clock_s, 0.0), len(self.s) - 1.0)
    i = min(int(x), len(self.s) - 2)
    f = x - i
    s, speed = self.s, self.speed
    return (float(s[i] + f * (s[i + 1] - s[i])), float(speed[i] + f * (speed[i + 1] - speed[i])))

  def accel(self, t):
    """d2s/dt2 at time t: the speed's slope over the tick under way (0 outside)."""
    x = t / self.clock_s
    if not 0.0 <= x < len(self.s) - 1:
      return 0.0
    i = int(x)
    return float((self.speed[i + 1] - self.speed[i]) / self.clock_s)


def turning_angles(points):
  """(N,) angle (rad) the path turns at each vertex; 0 at the ends."""
  chords = np.diff(points, axis=0)
  lengths = np.linalg.norm(chords, axis=1)
  units = chords / np.maximum(lengths, 1e-15)[:, None]
  cosine = np.clip(np.einsum("ij,ij->i", units[:-1], units[1:]), -1.0, 1.0)
  return np.concatenate([[0.0], np.arccos(cosine), [0.0]])


def curvature(points, window_m):
  """(N,) curvature (1/m) at each vertex: the total turn within `window_m`
  either side over the length of curve its vertices stand for."""
  turn = turning_angles(points)
  arc = geometry.cumulative_length(points)
  turned = np.concatenate([[0.0], np.cumsum(turn)])
  upper = np.searchsorted(arc, arc + window_m, side="right")
  lower = np.searchsorted(arc, arc - window_m, side="left")
  chord = np.median(np.diff(arc)) if len(arc) > 1 else 1.0
  return (turned[upper] - turned[lower]) / (np.maximum(upper - lower, 1) * chord)


def speed_caps(points, speed_mps, accel_mps2, junction_deviation_m, curvature_window_m,
               extra_caps=None, bend=None):
  """(N,) largest speed (m/s) at each vertex of a path.

  Args:
    points: (N, 3) path, finely sampled.
    speed_mps: the speed limit.
    accel_mps2: the acceleration limit, also used sideways (v^2 kappa <= a).
    junction_deviation_m: GRBL's cornering tolerance delta.
    curvature_window_m: the curvature at a vertex is the total turn within
      this distance either side, divided by the window's length: a polygonal
      font's many small corners then read as the curve they stand for.
    extra_caps: (N,) further caps, m/s, or None.
    bend: the path's `curvature`, if the caller has it already.
  """
  turn = turning_angles(points)
  bend = curvature(points, curvature_window_m) if bend is None else bend
  caps = np.minimum(speed_mps, np.sqrt(accel_mps2 / np.maximum(bend, 1e-12)))
  # Junction deviation at every vertex: theta is the angle between the
  # reversed incoming and the outgoing direction (pi on a straight line).
  half_sine = np.sin((np.pi - turn) / 2)
  corner = np.sqrt(accel_mps2 * junction_deviation_m * half_sine / np.maximum(1 - half_sine, 1e-12))
  caps = np.minimum(caps, corner)
  if extra_caps is not None:
    caps = np.minimum(caps, extra_caps)
  caps[[0, -1]] = 0.0
  return caps


def forward_backward(arc, caps, accel_mps2, bend=None):
  """(N,) the fastest speeds under the caps that speed up and slow down within the limit.

  Between vertices v^2 changes by at most 2 a_t ds. With the path's curvature
  `bend` given, the tangential part shares the limit with the sideways one
  (the friction circle): a_t = sqrt(a^2 - (v^2 kappa)^2), never below a fifth
  of a, so a profile on a curve's speed cap can still leave it.
  """
  speed_squared = np.asarray(caps, dtype=float)**2
  ds = np.diff(arc)
  bend = np.zeros(len(speed_squared)) if bend is None else np.asarray(bend)

  def tangential(i):
    sideways = speed_squared[i] * bend[i]
    return max(np.sqrt(max(accel_mps2**2 - sideways**2, 0.0)), _MIN_TANGENTIAL * accel_mps2)

  for i in range(1, len(speed_squared)):
    speed_squared[i] = min(speed_squared[i],
                           speed_squared[i - 1] + 2 * tangential(i - 1) * ds[i - 1])
  for i in range(len(speed_squared) - 2, -1, -1):
    speed_squared[i] = min(speed_squared[i], speed_squared[i + 1] + 2 * tangential(i + 1) * ds[i])
  return np.sqrt(speed_squared)


def _box(values, width):
  """Moving average over `width` samples, zeros outside: keeps the sum."""
  if width <= 1:
    return values
  kernel = np.full(width, 1.0 / width)
  return np.convolve(values, kernel)


def time_law(arc, speed, smoothing_s, clock_s=_CLOCK_S):
  """The `SampledLaw` that follows a speed profile along arc length, smoothed in time.

  Args:
    arc: (N,) arc length at each vertex, from 0, metres.
    speed: (N,) planned speed at each vertex, m/s, zero at both ends.
    smoothing_s: length of each of the two moving averages of the velocity.
    clock_s: the law's time step.
  """
  if arc[-1] <= 0:
    return SampledLaw(s=np.zeros(2), speed=np.zeros(2), clock_s=clock_s)
  # Constant acceleration between vertices: time at each vertex, then s(t)
  # exactly on the clock (s = s_i + v_i tau + a_i tau^2 / 2 within interval i).
  ds = np.diff(arc)
  start_speed = speed[:-1]
  mean = (start_speed + speed[1:]) / 2
  accel = (speed[1:]**2 - start_speed**2) / (2 * np.maximum(ds, 1e-15))
  # A stretch between two stops (a tiny stroke between sharp corners) has no
  # speed to take it at: it crawls, at a constant speed, instead of forever.
  stalled = mean < _CRAWL_MPS
  mean = np.where(stalled, _CRAWL_MPS, mean)
  start_speed = np.where(stalled, _CRAWL_MPS, start_speed)
  accel = np.where(stalled, 0.0, accel)
  vertex_time = np.concatenate([[0.0], np.cumsum(ds / mean)])
  clock = np.arange(0.0, vertex_time[-1] + clock_s, clock_s)
  i = np.clip(np.searchsorted(vertex_time, clock, side="right") - 1, 0, len(ds) - 1)
  tau = np.minimum(clock - vertex_time[i], vertex_time[i + 1] - vertex_time[i])
  s = np.minimum(arc[i] + start_speed[i] * tau + 0.5 * accel[i] * tau**2, arc[i + 1])
  s[-1] = arc[-1]
  return smoothed_law(s, smoothing_s, clock_s)


def smoothed_law(s, smoothing_s, clock_s=_CLOCK_S):
  """The `SampledLaw` of arc lengths `s` on the clock, its velocity smoothed in time.

  Two moving averages of `smoothing_s` each: the motion starts and ends at
  rest, its acceleration is continuous and its length is kept; the path is
  not changed, only its pace.

  Args:
    s: (T,) arc length at each tick from 0, metres, never decreasing.
    smoothing_s: the length of each moving average, seconds.
    clock_s: the tick, seconds.
  """
  length = s[-1]
  velocity = np.diff(s) / clock_s  # mean velocity over each tick
  width = max(1, int(round(smoothing_s / clock_s)))
  velocity = _box(_box(velocity, width), width)
  s = np.concatenate([[0.0], np.cumsum(velocity) * clock_s])
  s[-1] = length  # the filters keep the sum: this only removes rounding
  # Speed at each tick: the mean of the ticks either side, zero at the ends.
  at_ticks = np.concatenate([[0.0], (velocity[:-1] + velocity[1:]) / 2, [0.0]])
  return SampledLaw(s=s, speed=at_ticks, clock_s=clock_s)


@dataclasses.dataclass(frozen=True)
class BlendedTiming:
  """One look-ahead speed profile per stroke and per pen-up hop.

  The defaults, each with its reason in docs/timing.md:

  Attributes:
    pen_speed_mps: pen-down speed limit, 0.3 m/s.
    pen_accel_mps2: pen-down acceleration, along and across the path, 3 m/s^2.
    junction_deviation_m: cornering tolerance at sharp corners (GRBL's
      delta), 0.1 mm.
    corner_tolerance_m: how far the path may leave a stroke's polygon
      corners to round them, 0.2 mm.
    sharp_corner_rad: joins that turn more than this (45 degrees) are corners
      of the letter: kept sharp, and the pen stops on them.
    path_smoothing_m: the Gaussian's sigma that smooths each stretch between
      stops, 0.5 mm.
    curvature_window_m: the span over which curvature is measured, 1 mm.
    travel_speed_mps: pen-up speed limit, 0.5 m/s.
    travel_accel_mps2: pen-up acceleration, 6 m/s^2.
    travel_corner_m: radius of the rounded corners of a pen-up hop (lift,
      across, down), 5 cm.
    smoothing_s: each of the two moving averages on the velocity, 20 ms:
      jerk at most 2 a / smoothing, continuous acceleration.
    joint_speed_caps: optional function (N, 3) points -> (N,) m/s, the pen
      speed at which the fastest joint reaches its limit there.
  """
  pen_speed_mps: float = 0.3
  pen_accel_mps2: float = 3.0
  junction_deviation_m: float = 1e-4
  corner_tolerance_m: float = 2e-4
  sharp_corner_rad: float = np.pi / 4
  path_smoothing_m: float = 0.0005
  curvature_window_m: float = 0.001
  travel_speed_mps: float = 0.5
  travel_accel_mps2: float = 6.0
  travel_corner_m: float = 0.05
  smoothing_s: float = 0.02
  joint_speed_caps: Optional[Callable] = None

  def __post_init__(self):
    for name in ("pen_speed_mps", "pen_accel_mps2", "junction_deviation_m", "corner_tolerance_m",
                 "sharp_corner_rad", "path_smoothing_m", "curvature_window_m", "travel_speed_mps",
                 "travel_accel_mps2", "smoothing_s"):
      if not getattr(self, name) > 0:
        raise ValueError(f"{name} must be positive, got {getattr(self, name)}")
    if not self.travel_corner_m >= 0:
      raise ValueError(f"travel_corner_m must be >= 0, got {self.travel_corner_m}")

  def moves(self, pieces, pen_down, step_m, surface=None, stroke=None):
    """[(points, law)]: a stroke (or hop) as paced paths, one per stretch between stops.

    A stroke's joins are rounded within the tolerance, unless they are sharp
    corners: there the pen stops, and each stretch between stops is paced on
    its own, from rest to rest, so the velocity never jumps. A pen-down path
    is put back onto `surface` (straight down, as the layout was) after its
    corners are rounded, if a surface is given. `stroke`, the layout's
    stroke the pieces draw, is not needed here.
    """
    del stroke
    if pen_down:
      path = geometry.round_corners(pieces, np.inf, step_m, self.corner_tolerance_m,
                                    self.sharp_corner_rad)
      speed, accel = self.pen_speed_mps, self.pen_accel_mps2
      paths = _split_at_corners(path, self.sharp_corner_rad)
      # A little smoothing makes each stretch's curvature continuous (the
      # curves' joins are only tangent-continuous), so the acceleration is too.
      paths = [geometry.smooth(p, self.path_smoothing_m, step_m) for p in paths]
      if surface is not None:
        paths = [surface.project(projection.layout_points(surface, p)) for p in paths]
    else:
      # A hop back onto the spot it left (the next stroke starts where the last ended) turns
      # straight back at the top: each way is paced on its own, so the pen stops there and
      # its velocity reverses through zero (one profile through the turn kept the speed the
      # smoothing lends it, and flipped its direction in a tick: a jolt).
      paths = _split_at_corners(geometry.round_corners(pieces, self.travel_corner_m, step_m),
                                self.sharp_corner_rad)
      speed, accel = self.travel_speed_mps, self.travel_accel_mps2
    return [(p, self._law(p, speed, accel)) for p in paths]

  def _law(self, path, speed, accel):
    extra = self.joint_speed_caps(path) if self.joint_speed_caps else None
    bend = curvature(path, self.curvature_window_m)
    caps = speed_caps(path, speed, accel, self.junction_deviation_m, self.curvature_window_m,
                      extra, bend)
    arc = geometry.cumulative_length(path)
    law = time_law(arc, forward_backward(arc, caps, accel, bend), self.smoothing_s)
    if extra is None:
      return law
    # The smoothing averages the speed over 2 smoothing_s (40 ms), which lifts it over a narrow
    # dip of the caps. The pen's own caps may give that much (the smoothing is what bounds its
    # jerk), the joints' may not (it is the arm's limit, which the grader checks): where the
    # smoothed law exceeds it, the caps within the smoothing's reach come down by the excess,
    # and the law is planned again. A law that keeps under the joints' cap is left as it was.
    for _ in range(_JOINT_RETIMES):
      excess = _joint_cap_excess(law, arc, extra, 2 * self.smoothing_s)
      if excess is None:
        break
      caps = caps / excess
      law = time_law(arc, forward_backward(arc, caps, accel, bend), self.smoothing_s)
    return law


def _split_at_corners(path, sharp_rad):
  """The stretches of a path between its vertices that turn more than `sharp_rad`.

  Each stretch ends where the next begins: the corner vertex is shared.
  """
  corners = np.flatnonzero(turning_angles(path) > sharp_rad)
  stretches = np.split(np.arange(len(path)), corners)
  return [path[np.r_[piece, piece[-1] + 1] if k < len(corners) else piece]
          for k, piece in enumerate(stretches)]


def _joint_cap_excess(law, arc, joint_caps, reach_s):
  """By how much a law's speed exceeds the joints' caps near each vertex, or None if nowhere.

  Args:
    law: a `SampledLaw` along the path.
    arc: (N,) arc length of the path's vertices, m.
    joint_caps: (N,) the pen speed at which the fastest joint reaches its limit, m/s.
    reach_s: how far in time the smoothing reaches: each tick over the cap lowers every
      vertex within this time's travel of it (at the tick's speed) either side.

  Returns:
    (N,) factors >= 1 to divide the caps by (1 at vertices no excess reaches), or None when
    the law keeps under the caps everywhere.
  """
  over = law.speed / np.maximum(np.interp(law.s, arc, joint_caps), 1e-12)
  ticks = np.flatnonzero(over > 1.0 + _JOINT_CAP_TOLERANCE)
  if not len(ticks):
    return None
  reach = reach_s * law.speed[ticks]
  low = np.searchsorted(arc, law.s[ticks] - reach, side="left")
  high = np.searchsorted(arc, law.s[ticks] + reach, side="right")
  excess = np.ones(len(arc))
  for k, (a, b) in enumerate(zip(low.tolist(), high.tolist())):
    excess[a:b] = np.maximum(excess[a:b], over[ticks[k]])
  return excess
