"""The writer's own pace: a recorded stroke replayed, slowed uniformly until the arm keeps up.

A trace recorded with its times (InkML's T) says when the pen passed each
of its vertices. `RecordedTiming` replays that along each pen-down stroke
that has times (`layout.Stroke.time_s`): the pen passes each vertex at its
recorded time, every time stretched by one factor K >= 1 for the whole
episode, the smallest that keeps every stroke within the limits the
look-ahead timing writes under:

- the pen speed, `pen_speed_mps`, and the arm's joint-speed cap along the
  path (`joint_rates`, as the look-ahead has it);
- the pen acceleration along and across the path together,
  sqrt(a_t^2 + (v^2 kappa)^2) <= `pen_accel_mps2`;
- the joints' acceleration, `joint_accel_radps2` (`lookahead.planned_joint_accel`).

Stretching time by K divides every speed by K and every acceleration by
K^2, so the rhythm is kept: where the writer sped up and where they slowed
stays where it was, only slower. Between vertices the pen moves at the
mean speed; the velocity is then smoothed by the look-ahead's two moving
averages (`replay_smoothing_s`, stretched by K with the rest), which brings each
stroke to rest at its ends and bounds the acceleration of a tablet's
jagged samples. Strokes without times, and every pen-up hop, are timed by
the look-ahead profile, whose parameters this timing has.

Each stroke's law knows the K it alone needs (`ReplayLaw.needed_scale`);
`uniformly` stretches all of them by the largest, after they are planned
(docs/handwriting.md).
"""

import dataclasses
from typing import Optional

import numpy as np

from robowriter_dmc.planning import geometry
from robowriter_dmc.planning import lookahead
from robowriter_dmc.planning.surfaces import projection

_CLOCK_S = 0.002  # the controller's 500 Hz, as the look-ahead's laws


def replayed(vertex_arc_m, vertex_time_s, smoothing_s, clock_s=_CLOCK_S):
  """The `lookahead.SampledLaw` that passes each vertex's arc length at its time.

  Args:
    vertex_arc_m: (N,) arc length of each vertex along the path, from 0, m.
    vertex_time_s: (N,) when the pen is there, seconds, never decreasing.
    smoothing_s: each of the two moving averages on the velocity, s.
    clock_s: the law's tick, s.
  """
  time = np.asarray(vertex_time_s, dtype=float) - vertex_time_s[0]
  arc = np.asarray(vertex_arc_m, dtype=float)
  clock = np.arange(int(np.ceil(time[-1] / clock_s - 1e-9)) + 1) * clock_s
  s = np.interp(clock, time, arc)  # piecewise linear: the mean speed between vertices
  s[-1] = arc[-1]
  return lookahead.smoothed_law(s, smoothing_s, clock_s)


@dataclasses.dataclass(frozen=True, eq=False)
class ReplayLaw(lookahead.SampledLaw):
  """A recorded stroke's pace, stretched by `time_scale`: a `SampledLaw` that knows its source.

  Made by `replay_law`. Besides the law's own `s`, `speed` and `clock_s`:

  Attributes:
    vertex_arc_m: (N,) arc length of the stroke's vertices along its path, m.
    vertex_time_s: (N,) their recorded times, s from the stroke's start.
    smoothing_s: the look-ahead's velocity smoothing at the recorded pace, s.
    time_scale: K, how many times slower than recorded the stroke is written.
    needed_scale: the smallest K under which this stroke alone keeps the
      limits (see the module's docstring); at least 1.
  """
  vertex_arc_m: np.ndarray = None
  vertex_time_s: np.ndarray = None
  smoothing_s: float = 0.0
  time_scale: float = 1.0
  needed_scale: float = 1.0

  def stretched(self, time_scale):
    """This stroke written `time_scale` times slower than recorded."""
    return replay_law(self.vertex_arc_m, self.vertex_time_s, self.smoothing_s, time_scale,
                      self.needed_scale)


def replay_law(vertex_arc_m, vertex_time_s, smoothing_s, time_scale=1.0, needed_scale=1.0):
  """The `ReplayLaw` of a stroke's vertices and recorded times, stretched by `time_scale`."""
  k = float(time_scale)
  law = replayed(vertex_arc_m, k * np.asarray(vertex_time_s, dtype=float), k * smoothing_s)
  return ReplayLaw(s=law.s, speed=law.speed, clock_s=law.clock_s, vertex_arc_m=vertex_arc_m,
                   vertex_time_s=vertex_time_s, smoothing_s=smoothing_s, time_scale=k,
                   needed_scale=needed_scale)


def needed_scale(law, path, speed_caps_mps, accel_mps2, curvature_window_m):
  """The smallest K >= 1 that brings a law (at the recorded pace) within the limits.

  Args:
    law: the stroke's `lookahead.SampledLaw` at K = 1.
    path: (N, 3) its path, m.
    speed_caps_mps: (N,) the largest speed at each point of the path, m/s.
    accel_mps2: the largest acceleration, along and across the path together.
    curvature_window_m: the span the path's curvature is measured over, m.
  """
  arc = geometry.cumulative_length(path)
  speed = law.speed
  cap = np.interp(law.s, arc, speed_caps_mps)
  bend = np.interp(law.s, arc, lookahead.curvature(path, curvature_window_m))
  along = np.gradient(speed, law.clock_s) if len(speed) > 1 else np.zeros_like(speed)
  accel = np.hypot(along, speed**2 * bend)
  by_speed = float(np.max(speed / np.maximum(cap, 1e-12)))
  by_accel = float(np.sqrt(np.max(accel) / accel_mps2))
  return max(1.0, by_speed, by_accel)


@dataclasses.dataclass(frozen=True)
class RecordedTiming(lookahead.BlendedTiming):
  """The look-ahead timing, but a recorded stroke keeps its writer's pace, slowed by K.

  Attributes (besides `lookahead.BlendedTiming`'s, whose pen speed and
  acceleration are the limits a replay keeps):
    replay_smoothing_s: each of the two moving averages on a replayed
      stroke's velocity at the recorded pace, 20 ms, not the look-ahead's
      10 (which the strokes without times and the hops keep): they are what
      smooth a tablet's jagged samples, and with less of them a replay needs
      a larger K (3.98 against 3.80 for the "Li Ang" sample, measured before
      the replayed path was smoothed too).
    time_scale: K for every recorded stroke; None (the default) lets each
      law carry its own needed K, which `uniformly` then makes one.
  """
  replay_smoothing_s: float = 0.02
  time_scale: Optional[float] = None

  def moves(self, pieces, pen_down, step_m, surface=None, stroke=None):
    """[(points, law)]: a recorded stroke replayed as one path; the rest as the look-ahead's.

    A stroke with times is written along its pieces as they are (sampled
    and on the surface): no corner is rounded, since the writer's own pace
    already slowed where the hand turned.
    """
    if not pen_down or stroke is None or stroke.time_s is None:
      return super().moves(pieces, pen_down, step_m, surface)
    joined = np.concatenate([pieces[0], *[p[1:] for p in pieces[1:]]])
    vertex_arc = np.concatenate([[0.0], np.cumsum([geometry.polyline_length(p)
                                                   for p in pieces])])
    # The look-ahead's light smoothing of the path (0.5 mm) rounds the tablet's corners: at an
    # unrounded one the pen's velocity turned within a tick, however slow the writer was there,
    # and the elbow took 50 rad/s^2. Each vertex keeps its time, at its place along the
    # smoothed path (corners cut shorten the arc a little).
    path = geometry.smooth(joined, self.path_smoothing_m, step_m)
    resampled = geometry.resample(joined, step_m)  # what `smooth` convolves, point by point
    vertex_arc = np.interp(vertex_arc, geometry.cumulative_length(resampled),
                           geometry.cumulative_length(path))
    if surface is not None:
      path = surface.project(projection.layout_points(surface, path))
    caps = np.full(len(path), self.pen_speed_mps)
    joint_caps, rates = self.joint_speed_caps(path)
    if joint_caps is not None:
      caps = np.minimum(caps, joint_caps)
    at_pace = replayed(vertex_arc, stroke.time_s, self.replay_smoothing_s)
    needed = needed_scale(at_pace, path, caps, self.pen_accel_mps2, self.curvature_window_m)
    if rates is not None:
      # The joints' acceleration too, which K divides by K^2 (at the writer's pace the
      # "Li Ang" sample's strokes asked up to 50 rad/s^2 of the elbow at the K the pen's needed).
      peak = float(np.abs(lookahead.planned_joint_accel(
          at_pace, geometry.cumulative_length(path), rates)).max())
      needed = max(needed, float(np.sqrt(peak / self.joint_accel_radps2)))
    law = replay_law(vertex_arc, np.asarray(stroke.time_s, dtype=float), self.replay_smoothing_s,
                     needed if self.time_scale is None else self.time_scale, needed)
    return [(path, law)]


def uniformly(moves, time_scale=None):
  """The moves with every replayed stroke stretched by one K: `time_scale`, or the largest needed.

  Args:
    moves: `plan.PathMove`s (anything with `law`; others pass unchanged).
    time_scale: K, or None for the largest `ReplayLaw.needed_scale`.

  Returns:
    (the moves, K); K is None when no move replays a recording.
  """
  replays = [m.law for m in moves if isinstance(getattr(m, "law", None), ReplayLaw)]
  if not replays:
    return list(moves), None
  k = max(law.needed_scale for law in replays) if time_scale is None else float(time_scale)
  return [dataclasses.replace(m, law=m.law.stretched(k))
          if isinstance(getattr(m, "law", None), ReplayLaw) and m.law.time_scale != k else m
          for m in moves], k


def time_scale_of(moves):
  """K of the moves' replayed strokes (`uniformly`'s), or None if none replays a recording."""
  scales = {m.law.time_scale for m in moves if isinstance(getattr(m, "law", None), ReplayLaw)}
  return max(scales) if scales else None
