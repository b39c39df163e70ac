"""The built-in controller: the plan's target now -> joint velocities -> position-servo targets.

The same controller moves the arm in the task's built-in mode and, as
`policies.builtin`, through the action in the external mode: both feed the
servos with `servo_targets`, so the two modes write the same ink.

A position servo exerts kp (ctrl - q) - kv dq. Aiming it at
q + (dt + kv/kp) dq* moves the joint by dq* dt over the step and feeds the
velocity forward (the kv/kp lead cancels the damping's lag); docs/ik.md.
"""

import mujoco
import numpy as np


def servo_targets(joint_pos, joint_vel, step_and_lead_s):
  """(6,) servo targets, rad, that move the joints at `joint_vel` (rad/s) from `joint_pos`.

  Args:
    joint_pos: (6,) joint angles now, rad.
    joint_vel: (6,) wanted joint velocities, rad/s.
    step_and_lead_s: (6,) the control step plus each servo's kv/kp, s.
  """
  return joint_pos + step_and_lead_s * joint_vel


class BuiltinController:
  """Damped-least-squares IK on the pen tip (and axis), joint-space tracking on joint moves.

  Args:
    kinematics: the task's `pen_kinematics.PenKinematics` (the arm's dofs consecutive).
    ik: an `ik.DifferentialIK`.
    pen_axis: function (3,) target -> (3,) unit pen axis wanted there.
    step_and_lead_s: (6,) the control step plus each servo's kv/kp, s.
    stiffness: (6,) each servo's kp, N m/rad.
    step_s: the control step, s.
  """

  def __init__(self, kinematics, ik, pen_axis, step_and_lead_s, stiffness, step_s):
    if not isinstance(kinematics.dof_index, slice):  # `_torque` reads views of them
      raise ValueError("the arm's joints must be consecutive in the model's dofs")
    self._kinematics = kinematics
    self._step_s = step_s
    self._ik = ik
    self._pen_axis = pen_axis
    self._step_and_lead_s = step_and_lead_s
    self._stiffness = stiffness
    # Per joint, as plain floats: the step's sums are made on six numbers.
    self._gains = list(zip(step_and_lead_s.tolist(), (step_and_lead_s - step_s).tolist(),
                           stiffness.tolist(), (stiffness * step_and_lead_s).tolist()))
    self._viewed = self._views = None  # `_torque`'s MjData, and its views and scratch
    self._sample = self._acc_before = None  # the last step's sample, and the one's before it

  def reset(self):
    """Forgets the last steps' samples: a new episode starts from rest."""
    self._sample = self._acc_before = None

  def _planned_acc_before(self, sample):
    """The plan's joint acceleration at the step before `sample`'s, rad/s^2, or None.

    Kept by the sample: asked again for the same sample (a policy called twice in a step),
    it gives the same.
    """
    if sample is not self._sample:
      self._acc_before = None if self._sample is None else self._sample.joint_acc
      self._sample = sample
    return self._acc_before

  def joint_velocity(self, model, data, sample):
    """(6,) joint velocities, rad/s, toward the plan's `sample` now.

    Args:
      model, data: the `MjModel` and the `MjData` of the arm, kinematics current.
      sample: the plan's `PlanSample` now (at the task's `plan_time_s`).
    """
    return np.array(self.velocities(model, data, sample))

  def velocities(self, model, data, sample):
    """`joint_velocity` as six floats (the task adds them to its servo targets as floats)."""
    half_step_s = 0.5 * self._step_s
    if sample.joint_pos is not None:
      q = data.qpos[self._kinematics.qpos_index]
      # Joint space: aim the servo at the plan now with its velocity and torque
      # fed forward, kp ctrl = kp q* + kv w* + M qdd* + c(q, dq), so the error
      # it leaves is zero at any constant speed (and no step's lead to undo at
      # the end of the move, which the overdamped servo would take 0.2 s over).
      # w* is the velocity over the coming step, dq* + qdd* dt / 2: the integrator
      # moves the joint by its velocity at the step's end, and with dq* alone the
      # servo lagged (kv/kp) qdd* dt / 2, 1.5 mrad where the approach handed over
      # to the descent, which the IK then closed within a step (docs/ik.md).
      # The velocity returned is the one `servo_targets` turns into that ctrl.
      self._planned_acc_before(sample)  # kept for the step after: a descent's first
      return [(p + lead * (v + half_step_s * a) + (m + (b - g)) / kp - x) / step_and_lead
              for p, v, a, (m, b, g), x, (step_and_lead, lead, kp, _) in zip(
                  sample.joint_pos.tolist(), sample.joint_vel.tolist(),
                  sample.joint_acc.tolist(), self._torque(model, data, sample.joint_acc),
                  q.tolist(), self._gains)]
    q, tip_pos, jacobian, tip_axis = self._kinematics.now(data)
    velocity = self._ik.tracking_velocity(q, tip_pos, jacobian, sample.tip_pos, sample.tip_vel,
                                          tip_axis, self._pen_axis(sample.tip_pos)).tolist()
    before = self._planned_acc_before(sample)
    if sample.joint_acc is None:
      return velocity
    # The joints' planned acceleration fed forward too, M qdd* / kp on the servo's target:
    # the IK's velocity alone leaves the servo to find the torque from a lag, and it overshot
    # the plan's 25 rad/s^2 by half where a hop's acceleration turned. The torque is the
    # step before's: the IK asks now for the plan's velocity now, which the joints reach at
    # the step's end, so this step's change of velocity is the one planned over the tick
    # that ended now. Fed the tick that starts now, the torque came a step early, and the
    # servos overshot a hop's 22.5 rad/s^2 to 28.4 with the velocity smoothed over 2 x 8 ms
    # (docs/ik.md). The velocity is the one over the coming step, as in joint space.
    torque_acc = sample.joint_acc if before is None else before
    return [v + half_step_s * a + (m + (b - g)) / fed_gain
            for v, a, (m, b, g), (_, _, _, fed_gain) in zip(
                velocity, sample.joint_acc.tolist(), self._torque(model, data, torque_acc),
                self._gains)]

  def _torque(self, model, data, joint_acc):
    """M qdd* + c(q, dq) on the arm's joints, N m, c the bias less the compensated gravity: per
    joint, the (M qdd*, bias, compensated gravity) the caller sums, M qdd* + (bias - gravity).

    MuJoCo's product into an array kept from step to step (allocating it cost as much as the
    product), the rest read from views of `data` made once: six floats of each, in the
    caller's sum of the step's terms.
    """
    if data is not self._viewed:
      index = self._kinematics.dof_index
      product = np.zeros(model.nv)
      # With the arm's joints the model's only ones, their accelerations are the product's
      # vector as they are; else they are written into a vector of the model's.
      accel = None if model.nv == len(product[index]) else np.zeros(model.nv)
      self._views = (product, accel, accel if accel is None else accel[index], product[index],
                     data.qfrc_bias[index], data.qfrc_gravcomp[index])
      self._viewed = data
    product, accel, arm_accel, arm_product, bias, gravcomp = self._views
    if accel is None:
      mujoco.mj_mulM(model, data, product, joint_acc)
    else:
      arm_accel[:] = joint_acc
      mujoco.mj_mulM(model, data, product, accel)
    return zip(arm_product.tolist(), bias.tolist(), gravcomp.tolist())
