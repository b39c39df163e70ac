"""The brush: how deep it presses along a stroke, and how wide the ink is at a depth.

A writing brush's bristles make a cone. Pressed a depth d past its tip, the
part on the paper is about as wide as the cone at that depth,

    w(d) = w_tip + 2 d tan(a),   clipped to [w_tip, w_belly],

1 mm at the tip and 6 mm at the belly for the default brush (a = 32 deg,
the belly reached 4 mm in). The planner varies d along each stroke the way
a calligrapher does (the brief's "Dynamic Z-Axis Modulation"):

- "Dun": press at the stroke's start, easing to the stroke's depth over a
  few millimetres, and press again at slow turns;
- "Ti": lift toward the tail, so the stroke ends in a thin point;
- lift slightly on fast straights.

A recorded hand's stroke that has its pen force (InkML's F, 0 to 1) is
pressed by it instead: the depth runs linearly from `light_m` at no force to
`heavy_m`, the belly, at the recording's full force, so a heavy press
writes a wide stroke and the writer's own Dun and Ti are the ones written.

The depth is planned; the width is measured from the depth the simulated
tip really reached (`WritingTask.ink_widths`). Figures: docs/contact.md.
"""

import dataclasses

import numpy as np

from robowriter_dmc.planning import geometry
from robowriter_dmc.planning import lookahead

WIDTH_TIP_M = 0.001
WIDTH_BELLY_M = 0.006
DEPTH_BELLY_M = 0.004
_SLOPE = (WIDTH_BELLY_M - WIDTH_TIP_M) / DEPTH_BELLY_M  # 2 tan(a)
# A turn's rate is read over this far either side, m.
_TURN_WINDOW_M = 0.002
# The depth pressed is smoothed in time by two centred moving averages of this each, s.
DEPTH_SMOOTHING_S = 0.02


def width_from_depth(depth_m):
  """The ink's width (m) for the brush pressed `depth_m` past its tip (<= 0: just touching).

  Takes an array, or a float (the per-step case, in plain floats).
  """
  if isinstance(depth_m, float):
    return min(WIDTH_TIP_M + _SLOPE * max(depth_m, 0.0), WIDTH_BELLY_M)
  depth = np.maximum(np.asarray(depth_m, dtype=float), 0.0)
  return np.minimum(WIDTH_TIP_M + _SLOPE * depth, WIDTH_BELLY_M)


@dataclasses.dataclass(frozen=True)
class BrushProfile:
  """How deep the brush presses along a stroke, metres.

  Attributes:
    depth_m: the stroke's body.
    press_m: at its start ("Dun"), easing to `depth_m` over `press_length_m`.
    tail_m: at its end ("Ti"), reached over the last `tail_fraction` of
      the stroke (at most `tail_length_m`).
    turn_m: extra at a slow, sharp turn (turning `turn_rad_per_m` or more).
    fast_lift_m: less at the plan's top speed, in proportion to the speed.
    light_m, heavy_m: a recorded stroke's depth at no force and at full
      force (`pressed`): just touching, and the belly.
  """
  depth_m: float = 0.0022
  press_m: float = 0.0036
  press_length_m: float = 0.003
  tail_m: float = 0.0002
  tail_fraction: float = 0.35
  tail_length_m: float = 0.012
  turn_m: float = 0.0012
  turn_rad_per_m: float = 300.0
  fast_lift_m: float = 0.0006
  light_m: float = 0.0002
  heavy_m: float = DEPTH_BELLY_M

  def pressed(self, force):
    """(N,) depths, metres, for a recorded stroke's (N,) pen force, 0 to 1."""
    return self.light_m + (self.heavy_m - self.light_m) * np.clip(force, 0.0, 1.0)

  def depths(self, points, speed_mps, top_speed_mps):
    """(N,) depths along one stroke's (N, 3) planned points, metres.

    Args:
      points: the stroke's points in writing order (the tip's planned path).
      speed_mps: (N,) the planned speed at each.
      top_speed_mps: the plan's top writing speed (for the fast lift).
    """
    points = np.asarray(points, dtype=float)
    step = np.linalg.norm(np.diff(points, axis=0), axis=1)
    arc = np.concatenate([[0.0], np.cumsum(step)])
    length = arc[-1]
    depth = self.depth_m + (self.press_m - self.depth_m) * np.exp(-arc / self.press_length_m)
    tail = min(self.tail_fraction * length, self.tail_length_m)
    if tail > 0:
      to_go = np.clip((length - arc) / tail, 0.0, 1.0)  # 1 before the tail, 0 at the end
      depth = self.tail_m + (depth - self.tail_m) * to_go
    slow = 1.0 - np.clip(np.asarray(speed_mps) / max(top_speed_mps, 1e-9), 0.0, 1.0)
    turning = lookahead.curvature(points, _TURN_WINDOW_M) / self.turn_rad_per_m
    depth = depth + self.turn_m * slow * np.clip(turning, 0.0, 1.0) * (to_go if tail > 0 else 1.0)
    depth = depth - self.fast_lift_m * (1.0 - slow)
    return np.clip(depth, 0.0, DEPTH_BELLY_M)


def tick_depths(position, velocity, pen_down, surface, profile=None, fade_m=0.01, force=None):
  """The depth to press at each tick of a tabulated plan, metres.

  Each stroke (a run of pen-down ticks) gets `profile.depths`, or, if it has
  a recorded force at every tick, `profile.pressed`; the depth
  fades in over the last `fade_m` of the descent before a stroke, and out
  over the first of the lift after it, by the plan's height over the surface
  (with `fade_m` None, over each stretch of pen-up ticks from its own highest:
  nothing at a hop's top, where a descent takes over from the approach).

  Args:
    position, velocity: (T, 3) the plan's tip target (m) and velocity (m/s)
      at each tick (zeros where the plan moves in joint space).
    pen_down: (T,) bool, the plan's pen-down flag.
    surface: the planned `Surface`.
    profile: a `BrushProfile`; the default one if None.
    fade_m: the height over which the depth fades in and out, m, or None.
    force: (T,) the plan's recorded pen force, 0 to 1, NaN where it has
      none; or None.
  """
  profile = profile or BrushProfile()
  pen_down = np.asarray(pen_down, bool)
  depth = np.zeros(len(pen_down))
  speed = np.linalg.norm(velocity, axis=1)
  top_speed = float(speed[pen_down].max(initial=0.0))
  runs = geometry.runs(pen_down)
  for start, stop in runs:
    recorded = None if force is None else np.asarray(force[start:stop], dtype=float)
    if recorded is not None and np.all(np.isfinite(recorded)):
      depth[start:stop] = profile.pressed(recorded)
    else:
      depth[start:stop] = profile.depths(position[start:stop], speed[start:stop], top_speed)
  if not runs:
    return depth
  # Pen up: the depth of the nearest stroke's end, faded by the height.
  ticks = np.arange(len(depth))
  starts = np.array([s for s, _ in runs])
  stops = np.array([e for _, e in runs])
  next_run = np.searchsorted(starts, ticks).clip(0, len(runs) - 1)
  last_run = (np.searchsorted(stops, ticks, side="right") - 1).clip(0, len(runs) - 1)
  to_next, from_last = starts[next_run] - ticks, ticks - (stops[last_run] - 1)
  use_next = (to_next >= 0) & ((from_last < 0) | (to_next < from_last))
  nearest = np.where(use_next, depth[starts[next_run]], depth[stops[last_run] - 1])
  up = ~pen_down & np.any(position != 0.0, axis=1)
  height = np.zeros(len(depth))
  height[up] = np.asarray(surface.signed_distance(position[up]))
  fade = np.full(len(depth), fade_m if fade_m is not None else np.inf)
  if fade_m is None:
    for start, stop in geometry.runs(up):
      fade[start:stop] = max(float(height[start:stop].max()), 1e-9)
  depth[up] = nearest[up] * np.clip(1.0 - height[up] / fade[up], 0.0, 1.0)
  return depth


def smoothed_depths(depth, step_s, smoothing_s=DEPTH_SMOOTHING_S):
  """The tick depths as the brush presses them: smoothed in time, with their rate.

  The planned depth changes along the path, and so in time at the path's
  speed: its turn term switches on within a sample (0.5 mm) where the
  curvature window reaches a corner, which at 0.1 m/s would move the tip
  1 mm along the normal in a few ticks (the arm's wrist took 400 rad/s^2 to
  follow). Two centred moving averages of `smoothing_s` each make the depth's
  rate continuous and bound its second derivative by the step over
  smoothing_s^2 (1.2 mm over 20 ms: 3 m/s^2), without delaying it.

  Args:
    depth: (T,) depths at the plan's ticks, m (`tick_depths`).
    step_s: the tick, s.
    smoothing_s: each moving average's length, s.

  Returns:
    ((T,) depths, m, (T,) their rate of change, m/s).
  """
  depth = np.asarray(depth, dtype=float)
  width = max(1, int(round(smoothing_s / step_s)))
  kernel = np.convolve(np.full(width, 1.0 / width), np.full(width, 1.0 / width))
  half = (len(kernel) - 1) // 2
  # Held at the ends (at rest before and after the plan), centred: no delay.
  padded = np.concatenate([np.full(half, depth[0]), depth, np.full(len(kernel) - 1 - half,
                                                                    depth[-1])])
  smoothed = np.convolve(padded, kernel, mode="valid") if len(depth) else depth
  rate = np.gradient(smoothed, step_s) if len(smoothed) > 1 else np.zeros(len(smoothed))
  return smoothed, rate
