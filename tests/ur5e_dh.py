"""A MuJoCo-free UR5e for the planning-layer tests: DH forward kinematics and Jacobians.

Universal Robots' published DH parameters (see docs/model.md), with a pen
`PEN_LENGTH_M` along the flange's z axis.
"""

import numpy as np

DH = ((0.1625, 0.0, np.pi / 2), (0.0, -0.425, 0.0), (0.0, -0.3922, 0.0),
      (0.1333, 0.0, np.pi / 2), (0.0997, 0.0, -np.pi / 2), (0.0996, 0.0, 0.0))
PEN_LENGTH_M = 0.12


def frames(q):
  """The 7 homogeneous transforms base -> frame i (i = 0..6) at joint angles q."""
  transforms = [np.eye(4)]
  for (d, a, alpha), theta in zip(DH, q):
    ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    step = np.array([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st],
                     [0, sa, ca, d], [0, 0, 0, 1]])
    transforms.append(transforms[-1] @ step)
  return transforms


def kinematics(q):
  """(tip_pos, jac_pos, pen_axis, jac_rot) of the pen tip: the geometric Jacobian."""
  transforms = frames(q)
  flange = transforms[-1]
  axis = flange[:3, 2]
  tip = flange[:3, 3] + PEN_LENGTH_M * axis
  jac_pos, jac_rot = np.zeros((3, 6)), np.zeros((3, 6))
  for i in range(6):
    z, origin = transforms[i][:3, 2], transforms[i][:3, 3]
    jac_pos[:, i] = np.cross(z, tip - origin)
    jac_rot[:, i] = z
  return tip, jac_pos, axis, jac_rot
