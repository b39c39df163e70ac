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
    kinematics: the task's `pen_kinematics.PenKinematics`.
    ik: an `ik.DifferentialIK`.
    pen_axis: function (3,) target -> (3,) unit pen axis wanted there.
    step_and_lead_s: (6,) the control step plus each servo's kv/kp, s.
    stiffness: (6,) each servo's kp, N m/rad.
    step_s: the control step, s.
  """

  def __init__(self, kinematics, ik, pen_axis, step_and_lead_s, stiffness, step_s):
    self._kinematics = kinematics
    self._step_s = step_s
    self._ik = ik
    self._pen_axis = pen_axis
    self._step_and_lead_s = step_and_lead_s
    self._stiffness = stiffness
    self._fed_gain = stiffness * step_and_lead_s  # a torque fed forward, as a joint velocity
    self._accel = self._product = None  # scratch for `_torque`, (nv,)

  def joint_velocity(self, model, data, sample):
    """(6,) joint velocities, rad/s, toward the plan's `sample` now.

    Args:
      model, data: the `MjModel` and the `MjData` of the arm, kinematics current.
      sample: the plan's `PlanSample` now (at the task's `plan_time_s`).
    """
    kin = self._kinematics
    if sample.joint_pos is not None:
      q = data.qpos[kin.qpos_index]
      # Joint space: aim the servo at the plan now with its velocity and torque
      # fed forward, kp ctrl = kp q* + kv w* + M qdd* + c(q, dq), so the error
      # it leaves is zero at any constant speed (and no step's lead to undo at
      # the end of the move, which the overdamped servo would take 0.2 s over).
      # w* is the velocity over the coming step, dq* + qdd* dt / 2: the integrator
      # moves the joint by its velocity at the step's end, and with dq* alone the
      # servo lagged (kv/kp) qdd* dt / 2, 1.5 mrad where the approach handed over
      # to the descent, which the IK then closed within a step (docs/ik.md).
      torque = self._torque(model, data, sample.joint_acc)
      lead_s = self._step_and_lead_s - self._step_s
      velocity = sample.joint_vel + (0.5 * self._step_s) * sample.joint_acc
      ctrl = sample.joint_pos + lead_s * velocity + torque / self._stiffness
      return (ctrl - q) / self._step_and_lead_s  # the velocity `servo_targets` turns into ctrl
    q, tip_pos, jac_pos, tip_axis, jac_rot = kin.now(data)
    velocity = self._ik.joint_velocity(q, tip_pos, jac_pos, sample.tip_pos, sample.tip_vel,
                                       tip_axis, jac_rot, self._pen_axis(sample.tip_pos))
    if sample.joint_acc is None:
      return velocity
    # The joints' planned acceleration fed forward too, M qdd* / kp on the servo's target:
    # the IK's velocity alone leaves the servo to find the torque from a lag, and it overshot
    # the plan's 25 rad/s^2 by half where a hop's acceleration turned.
    return (velocity + (0.5 * self._step_s) * sample.joint_acc
            + self._torque(model, data, sample.joint_acc) / self._fed_gain)

  def _torque(self, model, data, joint_acc):
    """(6,) M qdd* + c(q, dq) on the arm's joints, N m: c is the bias less the compensated gravity.

    Into arrays kept from step to step: allocating them cost as much as the product.
    """
    if self._accel is None or len(self._accel) != model.nv:
      self._accel, self._product = np.zeros(model.nv), np.zeros(model.nv)
    index = self._kinematics.dof_index
    self._accel[index] = joint_acc
    mujoco.mj_mulM(model, data, self._product, self._accel)
    return self._product[index] + (data.qfrc_bias[index] - data.qfrc_gravcomp[index])
