"""The writing tool: how it meets the surface, where the plan's target goes, and the ink it leaves.

A tool carries its pen (`pen`: the `entities.pen.Pen` the task attaches to
the arm's flange), and learns the episode's plan once the task has made it
(`prepare`), which it makes with the timing the tool asks for (`timing_for`:
the sprung nib lands each descent gently). The task steps every tool alike,
through three calls:

- `command(sample)`: the plan's target, pressed as the tool needs;
- `touch(distance_m)`: after the step, (ink width, press, force) where the
  tip is (the task checks that it is over the sheet);
- `ink_points(tip, distance_m, surface)`: where the ink lies for tips.

`Ballpoint` is the brief's kinematic pen (held on the surface, ink within
`ink.CONTACT_M` of it); `Brush` presses the depths `brush.tick_depths`
plans and inks as wide as the depth it reached; `SprungNib` touches the
surface for real and holds the force (`force.NormalForceController`).
"""

import dataclasses

import numpy as np

from robowriter_dmc.control import force as force_lib
from robowriter_dmc.entities import pen as pen_lib
from robowriter_dmc.planning import brush as brush_lib
from robowriter_dmc.planning import geometry
from robowriter_dmc.planning import lookahead
from robowriter_dmc.planning import plan as plan_lib
from robowriter_dmc.tasks import ink as ink_lib

# The look-ahead's descents come down their last 2 mm past the spring's share at most this
# fast, m and m/s.
_LANDING_M = 0.002
_LANDING_MPS = 0.1
# The least share of the normal force taken along the pen: cos 60 degrees, the steepest a
# surface is written at under a pen (`projection.MAX_STEEPNESS_DEG`).
_MIN_ALONG = 0.5
# The longest a stroke waits for the nib to touch (a seek of the largest
# correction, 15 mm at up to 0.15 m/s reached at 3 m/s^2, takes 125 ms), s.
_HOLD_MAX_S = 0.15


def may_hold(tool):
  """Whether `tool.holds` may ever keep the plan's clock where it is (`Ballpoint`'s never does)."""
  return type(tool).holds is not Ballpoint.holds


class Ballpoint:
  """The kinematic pen: the controller holds its tip on the surface; no contact is simulated.

  Args:
    pen: its `entities.pen.Pen`.
  """

  force_n = 0.0
  # The force held while writing, N: a kinematic tool holds none.
  setpoint_n = None

  def __init__(self, pen):
    self.pen = pen

  def prepare(self, plan, surface, pen_axis, lift_m, step_s):
    """Learns what the task planned: before the first episode, once.

    Args:
      plan: the episode's `plan.Plan` (tabulated).
      surface: the planned `Surface`.
      pen_axis: function (3,) target -> (3,) the unit pen axis held there,
        from flange to tip.
      lift_m: the plan's pen-up height, m.
      step_s: the control step (the plan's tick), s.
    """

  def timing_for(self, timing, lift_m):
    """The timing policy the plan is made with for this tool: `timing` itself."""
    del lift_m
    return timing

  def bind(self, physics):
    """Caches what the tool reads of a (newly compiled) physics."""

  def reset(self, surface):
    """Forgets the last episode; `surface` is where this one's plan writes."""

  def holds(self, sample, next_sample):
    """Whether the plan's clock waits at `sample` instead of moving on to `next_sample`."""
    del sample, next_sample
    return False

  def command(self, sample, time_s):
    """The plan's `sample` at `time_s`, as the controller should follow it."""
    del time_s
    return sample

  def touch(self, distance_m):
    """(ink width m, press m, force N) for a tip `distance_m` above the surface."""
    if abs(distance_m) <= ink_lib.CONTACT_M:
      return ink_lib.PEN_LINE_WIDTH_M, 0.0, 0.0
    return 0.0, 0.0, 0.0

  def ink_points(self, tip, distance_m, surface):
    """Where the ink of (N, 3) tips lies: at the tips."""
    del distance_m, surface
    return tip


class Brush(Ballpoint):
  """A kinematic brush, pressed the planned depth along the normal; ink as wide as it went in.

  Args:
    pen: its `entities.pen.Pen` (the brush's handle on the flange).
  """

  def timing_for(self, timing, lift_m):
    """The look-ahead timing with the joints' acceleration lowered by the press's stretch of
    the hops (up to the belly's 4 mm over the lift: `prepare`)."""
    if not isinstance(timing, lookahead.BlendedTiming):
      return timing
    return dataclasses.replace(
        timing, joint_accel_radps2=timing.joint_accel_radps2 / (
            1.0 + brush_lib.DEPTH_BELLY_M / lift_m))

  def prepare(self, plan, surface, pen_axis, lift_m, step_s):
    del pen_axis, lift_m
    ticks = plan.table()
    # The press fades in over the whole descent (and out over the lift), from nothing at the
    # hop's top: over its last 1 cm alone the Dun's 3.6 mm made the tip come down 1.36 times
    # as fast as the plan, and the joints decelerate as much faster.
    depth, rate = brush_lib.smoothed_depths(brush_lib.tick_depths(
        ticks["position"], ticks["velocity"], ticks["pen_down"] & ticks["cartesian"], surface,
        fade_m=None, force=ticks["force"]), step_s)
    self._depth, self._depth_rate = depth.tolist(), rate.tolist()
    self._surface, self._step_s = surface, step_s

  def reset(self, surface):
    self._surface = surface

  def command(self, sample, time_s):
    tick = int(round(time_s / self._step_s))
    if sample.tip_pos is None or tick >= len(self._depth) or not self._depth[tick]:
      return sample
    normal = self._surface.normal_at(sample.tip_pos)
    return plan_lib.PlanSample(pen_down=sample.pen_down,
                               tip_pos=sample.tip_pos - self._depth[tick] * normal,
                               tip_vel=sample.tip_vel - self._depth_rate[tick] * normal,
                               joint_acc=sample.joint_acc)

  def touch(self, distance_m):
    if distance_m > ink_lib.CONTACT_M:
      return 0.0, 0.0, 0.0
    press = max(0.0, -distance_m)
    return brush_lib.width_from_depth(press), press, 0.0

  def ink_points(self, tip, distance_m, surface):
    """Where the brush meets the surface: the tips moved back onto it along the normal."""
    return tip - np.asarray(distance_m)[:, None] * surface.normal(tip)


class SprungNib(Ballpoint):
  """The sprung nib in contact: its force read from MuJoCo, the plan's target pressed to hold it.

  The plan places the unpressed nib's end (the pen's `tip` site) on the
  planned surface; `command` moves that target along the pen's axis (the
  way the nib slides, so the nib stays on its point where the surface is
  tilted under a vertical pen) by the depth the force controller asks for,
  faded with the height over the whole hop: in over each descent, out over
  each lift, from nothing at the hop's top (`_hop_weights`). (Over the last
  1 cm alone, the spring's 5 mm made the holder come down 1.5 times as fast
  as the plan, and the joints decelerate as much faster; let go over 20 ms
  when a stroke ended, it took the wrist to 400 rad/s^2. Over the 5 cm, the
  holder moves at most 1.1 times the plan's pace, and the nib leaves the
  paper 4.5 mm up the lift, 0.1 mm across.)

  Its `prepare` takes the plan (the heights of its ticks above the planned
  surface weigh the depth) and the pen axis.

  Args:
    pen: the sprung `entities.pen.Pen`.
    setpoint_n: the pen force to hold while writing, N.
  """

  def __init__(self, pen, setpoint_n):
    super().__init__(pen)
    self.setpoint_n = setpoint_n

  def timing_for(self, timing, lift_m):
    """The look-ahead timing, landing each descent gently: its last `_LANDING_M` plus the
    spring's share at most `_LANDING_MPS` (touching the paper at the hops' full pace, 0.3 m/s,
    the nib's damper and the contact jolted the wrist to 33 rad/s^2); and with the joints'
    acceleration lowered by the share's stretch of the hops (`command`)."""
    if not isinstance(timing, lookahead.BlendedTiming):
      return timing
    share = self.setpoint_n / pen_lib.NIB_STIFFNESS_NPM
    return dataclasses.replace(
        timing, landing_speed_mps=_LANDING_MPS, landing_height_m=share + _LANDING_M,
        joint_accel_radps2=timing.joint_accel_radps2 / (1.0 + share / lift_m))

  def prepare(self, plan, surface, pen_axis, lift_m, step_s):
    del lift_m
    self._step_s, self._pen_axis = step_s, pen_axis
    self._weight = _hop_weights(plan.table(), surface).tolist()
    self._force = force_lib.NormalForceController(self.setpoint_n, pen_lib.NIB_STIFFNESS_NPM,
                                                  step_s)
    self.reset(surface)

  def bind(self, physics):
    self._data = physics.data.ptr
    self._force_adr = int(physics.bind(self.pen.nib_force_sensor).adr)
    self._nib_qpos = int(physics.bind(self.pen.nib_joint).qposadr)

  def reset(self, surface):
    self._surface = surface  # its normal weighs the force along the pen
    self._force.reset()
    self.force_n = self._travel_m = 0.0
    self._held_s = 0.0  # how long the plan's clock has waited for the nib to touch

  @property
  def correction_m(self):
    """How far past the planned surface the controller has found the real one, m."""
    return self._force.correction_m

  def holds(self, sample, next_sample):
    """A guarded approach: a stroke starts once the nib touches, not before.

    The plan's clock waits at the end of the descent (the pen still up, over
    the stroke's start) while the nib seeks a surface lower than planned: until
    it touches, the seek reaches the largest correction it may learn (farther
    down there is no surface to find), or `_HOLD_MAX_S` has passed. With the
    surface where planned, or higher, the nib touches on the way down and the
    clock never waits.
    """
    starting = next_sample.pen_down and not sample.pen_down and sample.tip_pos is not None
    if (not starting or self.force_n > force_lib.TOUCH_FORCE_N or self._held_s >= _HOLD_MAX_S
        or self._force.correction_m >= self._force.max_correction_m):
      self._held_s = 0.0
      return False
    self._held_s += self._step_s
    return True

  def command(self, sample, time_s):
    tick = int(round(time_s / self._step_s))
    if sample.tip_pos is None or tick >= len(self._weight):
      return sample
    axis = self._pen_axis(sample.tip_pos)
    # The share of the normal force the spring carries along the pen (cos of the pen against
    # the normal; 1 along it): the controller holds the force along the pen it presses with.
    (nx, ny, nz), (ax, ay, az) = self._surface.normal_at(sample.tip_pos).tolist(), axis.tolist()
    along = max(-(nx * ax + ny * ay + nz * az), _MIN_ALONG)  # plain floats: this runs every step
    # Held before a stroke, the force controller writes already: it seeks the surface.
    depth = self._force.depth(self.force_n, sample.pen_down or self._held_s > 0.0,
                              spring_n=pen_lib.NIB_STIFFNESS_NPM * self._travel_m, along=along)
    # The spring's share and the surface's correction: a 10 mm correction faded over 10 mm
    # doubled the lift's speed.
    offset = depth * self._weight[tick]
    if offset == 0.0:
      return sample
    return plan_lib.PlanSample(pen_down=sample.pen_down,
                               tip_pos=sample.tip_pos + offset * axis,
                               tip_vel=sample.tip_vel, joint_acc=sample.joint_acc)

  def touch(self, distance_m):
    """Ink where the normal force on the nib exceeds `force.TOUCH_FORCE_N`.

    The force is the nib's touch sensor's: the contacts' forces as the step
    just taken solved them.
    """
    del distance_m
    data = self._data
    total = self.force_n = float(data.sensordata[self._force_adr])
    press = self._travel_m = float(data.qpos[self._nib_qpos])
    width = ink_lib.PEN_LINE_WIDTH_M if total > force_lib.TOUCH_FORCE_N else 0.0
    return width, press, total


def _hop_weights(ticks, surface):
  """(T,) how much of the sprung nib's depth to press at each tick of the plan's table.

  1 with the pen down, 0 in joint space, and on the way up and down between,
  1 - h / h_top with h the height above the surface and h_top the highest of
  that stretch of pen-up ticks: 0 at the top of every hop, and so where a
  descent takes over from the approach and the return from the last lift
  (over a sphere the top of a 5 cm lift is less than 5 cm from the surface).
  """
  weight = np.where(ticks["pen_down"], 1.0, 0.0)
  for start, stop in geometry.runs(ticks["cartesian"] & ~ticks["pen_down"]):
    height = np.maximum(np.asarray(surface.signed_distance(ticks["position"][start:stop])), 0.0)
    top = float(height.max())
    weight[start:stop] = np.clip(1.0 - height / top, 0.0, 1.0) if top > 0 else 1.0
  return weight
