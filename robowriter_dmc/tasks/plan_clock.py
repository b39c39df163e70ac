"""The episode's plan as the task follows it: its clock, the sample now, and the target it gives.

The clock moves on by a control step each step, unless the writing tool
holds it (a sprung nib waits at the end of a descent until it touches:
`tools.SprungNib.holds`). Without a hold it agrees with MuJoCo's clock to
the bit: both make the same sums. The target is where the sample puts the
pen tip: a Cartesian sample's own, or for a joint move, where the arm's
kinematics put the tip at the sample's joints.
"""

import numpy as np

from robowriter_dmc.tasks import tools


class PlanClock:
  """The plan's clock and its sample now, for the controller and the observations.

  Args:
    plan: the planned `plan.Plan` (each episode `start`s one).
    tool: the writing tool, whose `holds` may keep the clock where it is.
    pen_axis: function (3,) target -> (3,) unit pen axis wanted there.
    step_s: the control step, s.

  Attributes:
    plan: the episode's `plan.Plan`.
    time_s: the plan's clock, s.
    sample: the plan's `PlanSample` at `time_s`.
    move_index: the index of the plan's move under way.
    target_pos, target_vel, target_axis: (3,) where the pen tip should be
      (m), how fast it should move (m/s), and the pen's axis wanted there.
    pen_down: whether the pen should be writing.
  """

  def __init__(self, plan, tool, pen_axis, step_s):
    self._pen_axis, self._step_s = pen_axis, step_s
    # A tool that never holds the clock (the kinematic ones) is not asked, every step.
    self._holds = tool.holds if tools.may_hold(tool) else None
    self._kinematics = None
    self.plan, self.time_s, self.sample, self.move_index = plan, 0.0, None, 0
    # Before the first episode (the observations' specs are read then): at rest, nowhere.
    self.target_pos, self.target_vel, self.target_axis = np.zeros(3), np.zeros(3), np.zeros(3)
    self.pen_down = False

  def start(self, plan, kinematics):
    """Starts an episode's `plan` at 0 s; `kinematics(q) -> (tip, jac_pos, axis, jac_rot)`."""
    self.plan, self._kinematics, self.time_s = plan, kinematics, 0.0
    self._set(*plan.locate(0.0))

  def advance(self):
    """Moves the clock on a control step, unless the writing tool holds it there."""
    time_s = self.time_s + self._step_s
    move_index, sample = self.plan.locate(time_s)
    holds = self._holds
    if holds is None or not holds(self.sample, sample):
      self.time_s = time_s
      self._set(move_index, sample)

  @property
  def finished(self):
    """Whether the clock has reached the plan's end."""
    return self.time_s >= self.plan.duration_s

  @property
  def progress(self):
    """How far through the plan the clock is, 0 to 1."""
    return min(1.0, self.time_s / self.plan.duration_s)

  def _set(self, move_index, sample):
    self.move_index, self.sample = move_index, sample
    if sample.tip_pos is not None:
      self.target_pos, self.target_vel = sample.tip_pos, sample.tip_vel
      self.target_axis = self._pen_axis(sample.tip_pos)
    else:
      tip, jac_pos, axis, _ = self._kinematics(sample.joint_pos)
      self.target_pos, self.target_vel, self.target_axis = tip, jac_pos @ sample.joint_vel, axis
    self.pen_down = sample.pen_down
