"""Look-ahead speed profiles: one smooth pace along a whole path, the way CNC planners do it.

The profile is planned on the path's vertices (docs/timing.md derives it):

1. a speed cap at every vertex: the pen-speed limit, the curvature limit
   v^2 kappa <= a, the junction-deviation corner speed
   v^2 = a delta sin(theta/2) / (1 - sin(theta/2)) (GRBL's), and, given the
   arm's joint rates along the path (dq/ds), the joints' speed limit and the
   speed beyond which no acceleration keeps every joint's within its limit;
2. a forward and a backward pass, v_i^2 <= v_{i-1}^2 + 2 a ds, from rest to
   rest, the tangential acceleration also kept within what the joints'
   acceleration limit allows at that speed (`joint_accel_limits`);
3. the time law on a uniform clock, its velocity smoothed by two moving
   averages of `smoothing_s` each: the acceleration becomes continuous and the
   jerk bounded by 2 a / smoothing_s. Filtering in time only retimes the
   motion: the path stays exactly the same, the ends stay at rest, and the
   length is kept. Where the smoothing lifts the speed over the arm's cap, or
   its joints' acceleration over the limit, the profile is planned again
   under lowered caps or a lowered limit. The law carries the joints'
   planned acceleration, which the controller feeds forward.
"""

import dataclasses
from typing import Callable
from typing import Optional

import numpy as np

from robowriter_dmc.planning import geometry
from robowriter_dmc.planning.surfaces import projection
from robowriter_dmc.robots import ur5e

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
  """A time law tabulated on a uniform clock: s and ds/dt every `clock_s`.

  `joint_accel`, if given, is the joints' acceleration the law asks of the
  arm over each tick, (T, n) rad/s^2 (`BlendedTiming` with `joint_rates`):
  the controller feeds it forward.
  """
  s: np.ndarray
  speed: np.ndarray
  clock_s: float = _CLOCK_S
  joint_accel: Optional[np.ndarray] = None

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

  def joint_accel_at(self, t):
    """(n,) the joints' planned acceleration over the tick under way at time t, or None
    (zeros outside the law; None for a law without `joint_accel`)."""
    if self.joint_accel is None:
      return None
    i = int(round(t / self.clock_s))
    if not 0 <= i < len(self.joint_accel):
      return np.zeros(self.joint_accel.shape[1])
    return self.joint_accel[i]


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


def forward_backward(arc, caps, accel_mps2, bend=None, joint=None):
  """(N,) the fastest speeds under the caps that speed up and slow down within the limits.

  Between vertices v^2 changes by at most 2 a_t ds. With the path's curvature
  `bend` given, the tangential part shares the limit with the sideways one
  (the friction circle): a_t = sqrt(a^2 - (v^2 kappa)^2), never below a fifth
  of a, so a profile on a curve's speed cap can still leave it. With `joint`,
  the (c, d) of `joint_accel_limits`, the tangential acceleration also keeps
  every joint within its limit: d2s/dt2 within [max_j(-c_j - d_j v^2),
  min_j(c_j - d_j v^2)] (the caps must keep v^2 under its `x_max`).
  """
  speed_squared = np.asarray(caps, dtype=float)**2
  ds = np.diff(arc)
  bend = np.zeros(len(speed_squared)) if bend is None else np.asarray(bend)

  def tangential(i):
    sideways = speed_squared[i] * bend[i]
    return max(np.sqrt(max(accel_mps2**2 - sideways**2, 0.0)), _MIN_TANGENTIAL * accel_mps2)

  c, d = joint if joint is not None else (None, None)
  for i in range(1, len(speed_squared)):
    up = tangential(i - 1)
    if c is not None:
      up = min(up, float((c[i - 1] - d[i - 1] * speed_squared[i - 1]).min()))
    speed_squared[i] = min(speed_squared[i],
                           max(speed_squared[i - 1] + 2 * up * ds[i - 1], 0.0))
  for i in range(len(speed_squared) - 2, -1, -1):
    down = tangential(i + 1)
    if c is not None:
      down = min(down, float((c[i + 1] + d[i + 1] * speed_squared[i + 1]).min()))
    speed_squared[i] = min(speed_squared[i],
                           max(speed_squared[i + 1] + 2 * down * ds[i], 0.0))
  return np.sqrt(speed_squared)


def joint_accel_limits(rates, arc, accel_radps2):
  """The pen's tangential acceleration bounds, per vertex, that keep the joints within a limit.

  With r = dq/ds the joints' rates per unit pen speed (`ik.joint_rates`) and
  r' = dr/ds, the pen at speed v and tangential acceleration d2s/dt2 moves
  the joints at r v and accelerates them at r d2s/dt2 + r' v^2. Keeping
  |r_j d2s/dt2 + r'_j v^2| <= A for a joint with r_j != 0 is
  -c_j - d_j v^2 <= d2s/dt2 <= c_j - d_j v^2, c_j = A / |r_j|,
  d_j = sign(r_j) r'_j / |r_j|.

  Args:
    rates: (N, n) r at each vertex, rad/m.
    arc: (N,) the vertices' arc length, m.
    accel_radps2: A, rad/s^2.

  Returns:
    (c, d, x_max): (N, n), (N, n), and (N,) the largest v^2 (m^2/s^2) at which some
    tangential acceleration keeps every joint within A (the "maximum velocity
    curve": where a joint's r' v^2 alone exceeds what the others let d2s/dt2
    make up for, as a curve's v^2 kappa <= a).
  """
  rates = np.asarray(rates, dtype=float)
  spacing = np.maximum(np.gradient(np.asarray(arc, dtype=float)), 1e-9)[:, None]
  curl = np.gradient(rates, axis=0) / spacing if len(rates) > 1 else np.zeros_like(rates)
  size = np.abs(rates)
  live = size > 1e-9
  moving = np.where(live, size, 1.0)
  c = np.where(live, accel_radps2 / moving, np.inf)
  d = np.where(live, np.sign(rates) * curl / moving, 0.0)
  # Some d2s/dt2 fits every joint's range iff for every pair (j, k):
  # -c_j - d_j x <= c_k - d_k x, that is (d_k - d_j) x <= c_j + c_k.
  gap = d[:, None, :] - d[:, :, None]
  room = c[:, :, None] + c[:, None, :]
  with np.errstate(divide="ignore", invalid="ignore"):
    pairs = np.where(gap > 0, room / np.where(gap > 0, gap, 1.0), np.inf)
    # A joint the path does not move (r_j = 0) still turns at r'_j v^2.
    still = np.where(~live & (np.abs(curl) > 0), accel_radps2 / np.abs(curl), np.inf)
  x_max = np.minimum(pairs.min(axis=(1, 2)), still.min(axis=1))
  return np.where(live, c, 1e300), d, x_max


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
    travel_speed_mps: pen-up speed limit, 1 m/s (the UR5e's tool speed limit).
    travel_accel_mps2: pen-up acceleration, 10 m/s^2: a ceiling; the joints'
      acceleration binds the hops first.
    travel_corner_m: radius of the rounded corners of a pen-up hop (lift,
      across, down), 5 cm.
    travel_smoothing_m: the Gaussian's sigma that smooths a hop after its
      corners are rounded, 5 mm: continuous curvature.
    smoothing_s: each of the two moving averages on the velocity, 10 ms:
      jerk at most 2 a / smoothing, continuous acceleration (each move 20 ms
      longer; docs/timing.md).
    joint_speed_radps: the joints' speed limit while writing, 0.75 pi rad/s
      (a quarter of the UR5e's kept in reserve).
    travel_joint_speed_radps: the joints' speed limit on pen-up hops,
      0.9 pi rad/s.
    joint_accel_radps2: the joints' acceleration the profile keeps to,
      22.5 rad/s^2: a tenth of the UR5e's 25 kept in reserve, for what the
      arm does that the plan's model of it does not (docs/timing.md).
    joint_rates: optional function (N, 3) points -> (N, n) the joints' rates
      per unit pen speed along the path, rad/m (`ik.joint_rates`): with it,
      the joints' limits bind the profile too. Called once per path, in
      plan order.
    landing_speed_mps, landing_height_m: if the speed is given, a descent
      (a pen-up path that ends on the surface) comes down its last
      `landing_height_m` at most this fast: a sprung nib that touches the
      paper at the hops' full pace jolts the arm (the task sets it with
      contact).
  """
  pen_speed_mps: float = 0.3
  pen_accel_mps2: float = 3.0
  junction_deviation_m: float = 1e-4
  corner_tolerance_m: float = 2e-4
  sharp_corner_rad: float = np.pi / 4
  path_smoothing_m: float = 0.0005
  curvature_window_m: float = 0.001
  travel_speed_mps: float = 1.0
  travel_accel_mps2: float = 10.0
  travel_corner_m: float = 0.05
  travel_smoothing_m: float = 0.005
  smoothing_s: float = 0.010
  joint_speed_radps: float = 0.75 * ur5e.JOINT_SPEED_LIMIT_RADPS
  travel_joint_speed_radps: float = 0.9 * ur5e.JOINT_SPEED_LIMIT_RADPS
  joint_accel_radps2: float = 0.9 * ur5e.JOINT_ACCEL_LIMIT_RADPS2
  joint_rates: Optional[Callable] = None
  landing_speed_mps: Optional[float] = None
  landing_height_m: float = 0.007

  def __post_init__(self):
    for name in ("pen_speed_mps", "pen_accel_mps2", "junction_deviation_m", "corner_tolerance_m",
                 "sharp_corner_rad", "path_smoothing_m", "curvature_window_m", "travel_speed_mps",
                 "travel_accel_mps2", "travel_smoothing_m", "smoothing_s", "joint_speed_radps",
                 "travel_joint_speed_radps", "joint_accel_radps2"):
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
      # The rounding's curvature steps where it meets a straight piece: at speed, a step of the
      # joints' acceleration (0 to 25 rad/s^2 within a tick), which the servos overshot by half.
      # Smoothed, its curvature is continuous; and each hop is stretched back up to the height
      # it had (the smoothing cut the top of a short one by up to 2.6 mm).
      paths = [_kept_height(geometry.smooth(p, self.travel_smoothing_m, step_m), p, surface)
               for p in paths]
      speed, accel = self.travel_speed_mps, self.travel_accel_mps2
      if self.landing_speed_mps is not None and surface is not None:
        return [(p, self._law(p, speed, accel, pen_down, self._landing_caps(p, surface)))
                for p in paths]
    return [(p, self._law(p, speed, accel, pen_down)) for p in paths]

  def _landing_caps(self, path, surface):
    """(N,) the landing's speed caps along a pen-up path (inf where none), or None."""
    if abs(float(surface.signed_distance(path[-1]))) > 1e-6:
      return None  # not a descent: it ends above the surface
    to_go = geometry.cumulative_length(path)[-1] - geometry.cumulative_length(path)
    return np.where(to_go <= self.landing_height_m, self.landing_speed_mps, np.inf)

  def joint_speed_caps(self, path, pen_down=True):
    """((N,) the pen speed at which the fastest joint reaches its speed limit, m/s, (N, n) the
    joints' rates, rad/m) along `path`; (None, None) without `joint_rates`."""
    if self.joint_rates is None:
      return None, None
    rates = np.asarray(self.joint_rates(path))
    limit = self.joint_speed_radps if pen_down else self.travel_joint_speed_radps
    return limit / np.maximum(np.abs(rates).max(axis=1), 1e-12), rates

  def _law(self, path, speed, accel, pen_down=True, landing=None):
    extra, rates = self.joint_speed_caps(path, pen_down)
    if landing is not None:
      extra = landing if extra is None else np.minimum(extra, landing)
    bend = curvature(path, self.curvature_window_m)
    arc = geometry.cumulative_length(path)
    joint = None
    if rates is not None:
      c, d, x_max = joint_accel_limits(rates, arc, self.joint_accel_radps2)
      extra, joint = np.minimum(extra, np.sqrt(x_max)), (c, d)
    caps = speed_caps(path, speed, accel, self.junction_deviation_m, self.curvature_window_m,
                      extra, bend)
    law = time_law(arc, forward_backward(arc, caps, accel, bend, joint), self.smoothing_s)
    if rates is None:
      return law
    # The smoothing averages the speed over 2 smoothing_s (40 ms), which lifts it over a narrow
    # dip of the caps. The pen's own caps may give that much (the smoothing is what bounds its
    # jerk), the joints' may not (it is the arm's limit, which the grader checks): where the
    # smoothed law exceeds it, the caps within the smoothing's reach come down by the excess,
    # and the law is planned again. A law that keeps under the joints' cap is left as it was.
    # The same for the joints' acceleration, which the smoothing averages too: over it, the
    # whole path is planned again with the limit lowered by the excess.
    limit = self.joint_accel_radps2
    for _ in range(_JOINT_RETIMES):
      excess = _joint_cap_excess(law, arc, extra, 2 * self.smoothing_s)
      over = _joint_accel_excess(law, arc, rates, self.joint_accel_radps2)
      if excess is None and over is None:
        break
      if excess is not None:
        caps = caps / excess
      if over is not None:
        limit /= over
        c, d, x_max = joint_accel_limits(rates, arc, limit)
        joint, caps = (c, d), np.minimum(caps, np.sqrt(x_max))
      law = time_law(arc, forward_backward(arc, caps, accel, bend, joint), self.smoothing_s)
    return dataclasses.replace(law, joint_accel=planned_joint_accel(law, arc, rates, True))


def _kept_height(smoothed, path, surface):
  """`smoothed` with its height over `surface` scaled so that its top is `path`'s again.

  The height is along the ray the layout projects each point by (straight up
  over a plane or a sphere written from above): its ends, on the surface or at
  the top of a lift, stay where they are. Without a surface, `smoothed`.
  """
  if surface is None:
    return smoothed

  def under(points):
    return surface.project(projection.layout_points(surface, points))

  below = under(smoothed)
  height = np.linalg.norm(smoothed - below, axis=1)
  top = float(height.max())
  wanted = float(np.linalg.norm(path - under(path), axis=1).max())
  if not top > 0 or wanted <= top:
    return smoothed
  return below + (smoothed - below) * (wanted / top)


def _split_at_corners(path, sharp_rad):
  """The stretches of a path between its vertices that turn more than `sharp_rad`.

  Each stretch ends where the next begins: the corner vertex is shared.
  """
  corners = np.flatnonzero(turning_angles(path) > sharp_rad)
  stretches = np.split(np.arange(len(path)), corners)
  return [path[np.r_[piece, piece[-1] + 1] if k < len(corners) else piece]
          for k, piece in enumerate(stretches)]


def planned_joint_accel(law, arc, rates, over_the_tick=False):
  """(T, n) the joints' acceleration along a law, rad/s^2: r d2s/dt2 + r' v^2
  (`joint_accel_limits`), r and r' (`rates`, (N, n) rad/m at the path's vertices, whose arc
  length is `arc`) interpolated at each tick's arc length.

  d2s/dt2 is the speed's slope at each tick (central), or with `over_the_tick`
  over the tick that starts there (what the controller feeds forward; 0 on the
  last).
  """
  spacing = np.maximum(np.gradient(arc), 1e-9)[:, None]
  curl = np.gradient(rates, axis=0) / spacing
  if over_the_tick:
    along = np.append(np.diff(law.speed), 0.0) / law.clock_s
  else:
    along = np.gradient(law.speed, law.clock_s)
  r = np.stack([np.interp(law.s, arc, rates[:, j]) for j in range(rates.shape[1])], axis=1)
  rp = np.stack([np.interp(law.s, arc, curl[:, j]) for j in range(rates.shape[1])], axis=1)
  return r * along[:, None] + rp * (law.speed**2)[:, None]


def _joint_accel_excess(law, arc, rates, limit_radps2):
  """By how much a law's joint accelerations exceed the limit anywhere, or None if nowhere."""
  if len(law.s) < 3:
    return None
  over = float(np.abs(planned_joint_accel(law, arc, rates)).max()) / limit_radps2
  return over if over > 1.0 + _JOINT_CAP_TOLERANCE else None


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
