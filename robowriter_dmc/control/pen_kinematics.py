"""Pen-tip position, pen axis and their Jacobians, read from MuJoCo.

This is the bridge between the simulator and the numpy-only `ik` module.
"""

import mujoco
import numpy as np


def as_slice(indices):
  """A slice for consecutive indices (cheaper to index with), else the array."""
  indices = np.asarray(indices)
  if len(indices) and np.array_equal(indices, np.arange(indices[0], indices[0] + len(indices))):
    return slice(int(indices[0]), int(indices[0]) + len(indices))
  return indices


class PenKinematics:
  """Kinematics of the pen tip site with respect to the arm's joints.

  Args:
    physics: the environment's `mjcf.Physics`.
    joints: the arm's MJCF joint elements, in order.
    tip_site: the pen tip's MJCF site element.
  """

  def __init__(self, physics, joints, tip_site):
    self._model = physics.model.ptr
    self._scratch = mujoco.MjData(self._model)
    self.qpos_index = as_slice(physics.bind(joints).qposadr)
    self.dof_index = as_slice(physics.bind(joints).dofadr)
    self.site_id = int(physics.bind(tip_site).element_id)
    self._jacobian = np.zeros((6, self._model.nv))  # positional rows, then rotational
    self._jac_pos, self._jac_rot = self._jacobian[:3], self._jacobian[3:]
    self._all_dofs = self.dof_index == slice(0, self._model.nv)
    self._viewed = self._views = None  # `now`'s MjData, and its views

  def read(self, data):
    """(tip_pos, jac_pos, pen_axis, jac_rot) from `data` whose kinematics are current.

    The axis is the pen's direction from flange to tip (unit vector); the
    Jacobians are (3, n) over the arm's joints.
    """
    mujoco.mj_jacSite(self._model, data, self._jac_pos, self._jac_rot, self.site_id)
    jacobian = self._jacobian.copy() if self._all_dofs else self._jacobian[:, self.dof_index]
    axis = data.site_xmat[self.site_id, 2::3].copy()  # the site frame's z column
    return data.site_xpos[self.site_id].copy(), jacobian[:3], axis, jacobian[3:]

  def now(self, data):
    """(joint_pos, tip_pos, jacobian, pen_axis) of `data` whose kinematics are current.

    `read` and the joints' angles, without copies: for a caller that uses
    them at once (the controller, every step). The Jacobian is `read`'s two
    stacked, (6, n): positional rows, then rotational. The angles, the tip
    and the axis are views of `data` (made once per MjData: MuJoCo writes
    into the same memory each step), the Jacobian this object's own; all
    change with the next step, or the next call.
    """
    if data is not self._viewed:
      joint_pos = data.qpos[self.qpos_index] if isinstance(self.qpos_index, slice) else None
      self._views = joint_pos, data.site_xpos[self.site_id], data.site_xmat[self.site_id, 2::3]
      self._viewed = data
    joint_pos, tip_pos, axis = self._views
    if joint_pos is None:  # joints not consecutive in qpos: no view of them
      joint_pos = data.qpos[self.qpos_index]
    mujoco.mj_jacSite(self._model, data, self._jac_pos, self._jac_rot, self.site_id)
    jacobian = self._jacobian if self._all_dofs else self._jacobian[:, self.dof_index]
    return joint_pos, tip_pos, jacobian, axis

  def at(self, joint_pos):
    """Like `read`, for the arm at `joint_pos` (rad), on a scratch copy of the state."""
    self._scratch.qpos[self.qpos_index] = joint_pos
    mujoco.mj_kinematics(self._model, self._scratch)
    mujoco.mj_comPos(self._model, self._scratch)
    return self.read(self._scratch)

  def tip_at(self, joint_pos):
    """(3,) tip position for the arm at `joint_pos` (rad): forward kinematics only."""
    self._scratch.qpos[self.qpos_index] = joint_pos
    mujoco.mj_kinematics(self._model, self._scratch)
    return self._scratch.site_xpos[self.site_id].copy()
