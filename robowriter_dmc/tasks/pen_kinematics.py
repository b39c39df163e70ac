"""Pen-tip position, pen axis and their Jacobians, read from MuJoCo.

This is the bridge between the simulator and the numpy-only `ik` module.
"""

import mujoco
import numpy as np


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
    self.qpos_index = np.array(physics.bind(joints).qposadr)
    self.dof_index = np.array(physics.bind(joints).dofadr)
    self.site_id = int(physics.bind(tip_site).element_id)
    self._jac_pos = np.zeros((3, self._model.nv))
    self._jac_rot = np.zeros((3, self._model.nv))

  def read(self, data):
    """(tip_pos, jac_pos, pen_axis, jac_rot) from `data` whose kinematics are current.

    The axis is the pen's direction from flange to tip (unit vector); the
    Jacobians are (3, n) over the arm's joints.
    """
    mujoco.mj_jacSite(self._model, data, self._jac_pos, self._jac_rot, self.site_id)
    axis = data.site_xmat[self.site_id].reshape(3, 3)[:, 2]
    return (data.site_xpos[self.site_id].copy(), self._jac_pos[:, self.dof_index].copy(),
            axis.copy(), self._jac_rot[:, self.dof_index].copy())

  def at(self, joint_pos):
    """Like `read`, for the arm at `joint_pos` (rad), on a scratch copy of the state."""
    self._scratch.qpos[self.qpos_index] = joint_pos
    mujoco.mj_kinematics(self._model, self._scratch)
    mujoco.mj_comPos(self._model, self._scratch)
    return self.read(self._scratch)
