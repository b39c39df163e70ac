"""Holding the pen's force on the surface: an admittance along the surface normal.

The nib rides on a spring of stiffness k (`entities.pen`), so pressing the
pen's holder a depth d past the surface (from the unpressed nib's end)
presses with F = k d once the nib touches. The controller commands that
depth: the spring's share F*/k for the setpoint F*, plus a correction e
that learns where the surface really is,

    de/dt = clip(F* - F, -F*, F*) / b      while touching,
  de/dt = v_seek                          while writing and not touching,

an admittance of damping b (F measured): pressed too hard, the holder backs
off at up to F*/b (with the pen up, that is all it does: a lift lets the
force go, and is not to be chased); with no contact while the plan writes, it seeks the
surface faster, at v_seek (a guarded move; after 10 ms free, so a bounce
does not count), on through the touch, slowing as the nib's spring takes
0.8 F* (its force, not the contact's, which spikes at a landing), and the
admittance takes over where its own rate is the seek's. The rate de/dt
changes at most at 3 m/s^2, the pen's own acceleration limit: the holder's
velocity never steps. e is kept between strokes (the surface's error
stays), and held while the pen is up and free.

Where the pen meets the surface at an angle theta to its normal (a vertical
pen on a bottle's flank, a level one round a mug), F is the normal force, but
the holder presses along the pen: the spring carries F cos(theta), and a move
of the holder changes F by 1 / cos(theta) of what it would along the normal.
So the spring's share and the admittance both work on the force along the
pen, F cos(theta), with its setpoint F* cos(theta); and the error is taken
over the last two steps, F2 = (F_now + F_before) / 2, since the loop cannot
act at the control step's own rate:

    d = F* cos(theta) / k + e,    de/dt = cos(theta) clip(F* - F2, -F*, F*) / b.

That holds F* on the normal with the loop's gain that of a pen along it, and
e where the surface really is along the pen (0 where it is as planned, at any
angle). Without them the level pen at 45 degrees on a mug chattered at the
control step's 250 Hz, the force 0 and 3 N on alternate steps, the correction
following it by F*/b a step. Derivation and figures: docs/contact.md.
"""

import dataclasses

# The admittance's damping: backs off at up to F*/b = 0.1 m/s for 1 N ...
_DAMPING_NSPM = 10.0
# ... and the speed it seeks a surface that is not there, once the nib has
# been free this many steps while writing (a step's bounce is not a missing surface): as fast
# as it can still stop within the spring's 4 mm to 0.8 F* at `_RATE_ACCEL_MPS2`, sqrt(2 a x).
_SEEK_MPS = 0.15
_SEEK_AFTER_STEPS = 5
# The correction's rate changes at most this fast, m/s^2 (the pen's own pen-down acceleration
# limit): started at once, a seek stepped the holder's velocity by 0.25 m/s within a tick
# (380 rad/s^2 on the wrist), and the admittance, at a stroke's start on a surface higher than
# planned, by 0.05 m/s (49 rad/s^2).
_RATE_ACCEL_MPS2 = 3.0
# A seek presses on through the touch until the spring holds this share of
# the setpoint: from a bare touch the admittance alone takes b/k = 50 ms per e-fold.
_SEEK_UNTIL = 0.8
# Where a seek is: none, the surface not found yet, found and pressing on.
_NOT_SEEKING, _SEEKING, _PRESSING_ON = "not seeking", "seeking", "pressing on"
# Ink and the admittance count contact from this force on.
TOUCH_FORCE_N = 0.05


def admittance_rate_mps(force_n, setpoint_n, damping_nspm, along=1.0):
  """The admittance's de/dt, m/s: cos(theta) clip(F* - F, -F*, F*) / b.

  The error is clipped at the setpoint: an impact's spike does not throw the pen off.

  Args:
    force_n: the measured normal force F, N.
    setpoint_n: F*, N.
    damping_nspm: b, N s/m.
    along: cos(theta), the share of the normal force along the pen.
  """
  return along * min(max(setpoint_n - force_n, -setpoint_n), setpoint_n) / damping_nspm


@dataclasses.dataclass
class NormalForceController:
  """The depth to press to, from the measured contact force.

  Args:
    setpoint_n: the force to hold while writing, N.
    stiffness_npm: the nib spring's stiffness, N/m.
    step_s: the control step, s.
    max_correction_m: the largest surface error the correction may learn, m.
    damping_nspm: the admittance's damping b, N s/m.
    seek_mps: how fast it seeks the surface while writing without contact, m/s.
  """
  setpoint_n: float
  stiffness_npm: float
  step_s: float
  max_correction_m: float = 0.015
  damping_nspm: float = _DAMPING_NSPM
  seek_mps: float = _SEEK_MPS
  correction_m: float = 0.0

  def __post_init__(self):
    self._free_steps = 0
    self._last_n = None  # the force the step before, N
    self._seek = _NOT_SEEKING
    self._rate = 0.0  # the correction's rate the step before, m/s

  def reset(self):
    self.correction_m = 0.0
    self.__post_init__()

  def depth(self, force_n, pen_down, spring_n=None, along=1.0):
    """The depth to press the holder past the planned surface point now, m.

    Args:
      force_n: the contact's normal force on the nib, N.
      pen_down: whether the plan is writing.
      spring_n: the nib spring's force now (k times its travel), N: a seek
        presses on until it holds 0.8 of the setpoint's share along the pen.
        None: a seek ends at the touch.
      along: cos(theta), the pen's axis (the way the holder presses) against
        the surface's inward normal: the share of the normal force the spring
        carries along the pen, in (0, 1]; 1 for a pen along the normal.
    """
    rate = 0.0
    held = self.setpoint_n * along  # the setpoint's share along the pen
    touching = force_n > TOUCH_FORCE_N
    self._free_steps = 0 if touching else self._free_steps + 1
    if not pen_down:
      self._seek = _NOT_SEEKING
    elif self._free_steps > _SEEK_AFTER_STEPS:
      self._seek = _SEEKING
    elif touching and self._seek == _SEEKING:
      self._seek = _PRESSING_ON  # found: the spring's share is still to press
    # Over the last two steps: the loop cannot act at the step's own rate, and a contact
    # that alternates at it (as the nib's did on a mug's flank) drives no correction.
    mean = force_n if self._last_n is None else 0.5 * (force_n + self._last_n)
    admitted = admittance_rate_mps(mean, self.setpoint_n, self.damping_nspm, along)
    if self._seek == _PRESSING_ON:
      # Braking at the rate's limit to rest at the spring's share, v = sqrt(2 a x) with x the
      # travel left (stopped at once, the nib bounced off), until the admittance's own rate
      # takes over at the same speed (handed over at a fifth of the seek's, the wrist jolted).
      to_press_m = 0.0 if spring_n is None else (_SEEK_UNTIL * held - spring_n) / self.stiffness_npm
      rate = min(self.seek_mps, (2.0 * _RATE_ACCEL_MPS2 * max(to_press_m, 0.0))**0.5)
      if rate <= admitted or to_press_m <= 0.0:
        self._seek = _NOT_SEEKING
    if self._seek == _SEEKING:
      rate = self.seek_mps  # the surface is farther than planned
    elif self._seek == _NOT_SEEKING and (touching or (pen_down and
                                                      self._free_steps <= _SEEK_AFTER_STEPS)):
      if not pen_down:
        # Touching with the pen up (a lift leaving the paper, or a descent meeting a surface
        # higher than planned) it only backs off: chasing the force a lift lets go, it
        # pressed deeper at 0.1 m/s until the nib came free, and the arm jumped up then.
        admitted = min(admitted, 0.0)
      rate = admitted
    most = _RATE_ACCEL_MPS2 * self.step_s
    rate = self._rate = min(max(rate, self._rate - most), self._rate + most)
    self._last_n = force_n
    if rate:
      bound = self.max_correction_m  # plain floats: this runs every step
      self.correction_m = min(max(self.correction_m + rate * self.step_s, -bound), bound)
    return held / self.stiffness_npm + self.correction_m
