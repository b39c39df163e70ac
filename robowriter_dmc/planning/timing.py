"""Time laws: how far along a path the pen is at time t.

A time law maps time t in [0, duration] to arc length s(t) in [0, length] and
its rate ds/dt. Paths stay pure geometry; a law gives them a pace.
"""

import dataclasses

import numpy as np

from robowriter_dmc.planning import geometry

# Peak speed and peak acceleration of the minimum-jerk profile, as multiples of
# length / duration and length / duration^2: max u' = 15/8 at tau = 1/2, and
# max u'' = 10 sqrt(3) / 3 at tau = 1/2 -+ sqrt(3)/6.
_MINJERK_PEAK_SPEED = 15.0 / 8.0
_MINJERK_PEAK_ACCEL = 10.0 * np.sqrt(3.0) / 3.0


def minjerk(tau):
  """The minimum-jerk scaling u = 10 tau^3 - 15 tau^4 + 6 tau^5 and its derivatives.

  Args:
    tau: normalised time, scalar or array; clipped to [0, 1].

  Returns:
    (u, du/dtau, d2u/dtau2), each shaped like `tau`.
  """
  tau = np.clip(tau, 0.0, 1.0)
  u = tau**3 * (10.0 - 15.0 * tau + 6.0 * tau**2)
  du = 30.0 * tau**2 * (1.0 - tau)**2
  ddu = 60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau)
  return u, du, ddu


def minjerk_duration(distance, peak_speed, peak_accel, min_duration_s=0.0):
  """Shortest minimum-jerk duration that keeps under both peak limits.

  Args:
    distance: length to travel (metres, or radians for joints).
    peak_speed: largest allowed speed (per second).
    peak_accel: largest allowed acceleration (per second squared).
    min_duration_s: floor on the result, seconds.

  Returns:
    The duration in seconds.
  """
  if not (peak_speed > 0 and peak_accel > 0):
    raise ValueError("peak speed and acceleration must be positive, "
                     f"got {peak_speed}, {peak_accel}")
  return max(min_duration_s, _MINJERK_PEAK_SPEED * distance / peak_speed,
             np.sqrt(_MINJERK_PEAK_ACCEL * distance / peak_accel))


@dataclasses.dataclass(frozen=True)
class MinJerk:
  """Rest-to-rest minimum-jerk motion over `length` in `duration_s` seconds."""
  length: float
  duration_s: float

  def __post_init__(self):
    if not self.duration_s > 0:
      raise ValueError(f"duration must be positive, got {self.duration_s}")

  def at(self, t):
    """(s, ds/dt) at time t seconds from the start (clamped to the ends)."""
    u, du, _ = minjerk(t / self.duration_s)
    return self.length * u, self.length * du / self.duration_s


@dataclasses.dataclass(frozen=True)
class MinJerkTiming:
  """The course brief's timing: every segment starts and ends at rest.

  Attributes:
    pen_speed_mps: peak speed of a pen-down segment. 0.1 m/s writes the
      brief's fixed content in well under its 180 s limit.
    pen_accel_mps2: peak pen-down acceleration (AxiDraw's 1 m/s^2).
    travel_speed_mps: peak pen-up speed.
    travel_accel_mps2: peak pen-up acceleration (AxiDraw's 1.5 m/s^2).
    min_move_s: shortest move, so tiny segments are not jerked through.
  """
  pen_speed_mps: float = 0.1
  pen_accel_mps2: float = 1.0
  travel_speed_mps: float = 0.25
  travel_accel_mps2: float = 1.5
  min_move_s: float = 0.1

  def moves(self, pieces, pen_down, step_m, surface=None, stroke=None):
    """[(points, law)]: each piece of a stroke or hop its own move, from rest to rest."""
    del step_m, surface, stroke  # the pieces are sampled and on the surface already
    return [(points, self.law(geometry.polyline_length(points), pen_down)) for points in pieces]

  def law(self, length, pen_down):
    """The `MinJerk` law of one move of `length` metres, pen down or up."""
    speed, accel = ((self.pen_speed_mps, self.pen_accel_mps2) if pen_down else
                    (self.travel_speed_mps, self.travel_accel_mps2))
    return MinJerk(length=length,
                   duration_s=minjerk_duration(length, speed, accel, self.min_move_s))


