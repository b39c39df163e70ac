"""Differential inverse kinematics: damped least squares with null-space posture.

One step maps the arm's state and Jacobians to joint velocities (rad/s) that
move the pen tip toward its target; docs/ik.md derives it. Plain numpy (and
LAPACK's Cholesky solve, through scipy): the caller computes positions and
Jacobians (from MuJoCo, or anything else).

    e   = [v* + K_p (p* - p) ;  P K_a (a x a*)]       task-space velocity
    J   = [J_p ; P J_r]                                 P = I - a a^T
    J#  = J^T (J J^T + lambda^2 I)^-1                   damped least squares
    dq  = J# e + (I - J+ J) K_n (q_rest - q)            plus posture in the null space

The null-space projector uses the undamped pseudo-inverse J+: with the damped
one, (I - J# J) leaks lambda^2 (J J^T + lambda^2 I)^-1 J of the posture motion
into the tip, while I - J+ J is an exact projector, so the posture task never
moves the tip. (In the code P J_r is two rows, along two directions normal to
the pen: the same least-squares problem, with a full-rank J.) The axis rows
(present when an axis target is given) align the pen axis a with a* and leave
the spin about the pen free for the posture task.
"""

import dataclasses
import struct

import numpy as np
from scipy.linalg import lapack

# The vanishing damping of the undamped inverses (the controller's null-space
# projector, `pen_speed_limits`): J J^T's entries are of order 0.1 to 1 (m,
# and unit axis rows), so this is exact to 1e-12 away from singularities.
_NULL_SPACE_DAMPING = 1e-12
# The normal basis into the (5, 6) row selector [I 0; 0 N] of `tracking_velocity`, every
# control step: N is rows 3 and 4, columns 3 to 5 (the 3 zeros between them written again).
_PACK_NORMAL = struct.Struct("3d24x3d").pack_into
_NORMAL_OFFSET = (3 * 6 + 3) * 8
_DPOSV = lapack.dposv


@dataclasses.dataclass(frozen=True, eq=False)
class DifferentialIK:
  """Parameters of the damped-least-squares step.

  Attributes:
    rest_pose: (n,) joint angles the posture task pulls toward, rad (the
      UR5e's: `robots.ur5e.REST_POSE`).
    damping: lambda of damped least squares (the course brief: 0.1).
    position_gain_per_s: K_p, rate at which a tip position error is closed.
    axis_gain_per_s: K_a, rate at which a pen-axis error is closed.
    posture_gain_per_s: K_n, pull toward `rest_pose` in the null space.
  """
  rest_pose: np.ndarray
  damping: float = 0.1
  position_gain_per_s: float = 500.0
  axis_gain_per_s: float = 100.0
  posture_gain_per_s: float = 1.0

  def __post_init__(self):
    if not self.damping >= 0:
      raise ValueError(f"damping must be >= 0, got {self.damping}")
    # Taken off the damped J J^T + lambda^2 I, for the 3-row and 5-row tasks: J J^T plus the
    # vanishing damping (an ulp of J J^T's diagonal off its sum: far below that damping).
    object.__setattr__(self, "_undamping", {
        n: (self.damping**2 - _NULL_SPACE_DAMPING) * np.eye(n) for n in (3, 5)})
    object.__setattr__(self, "_scratch", {})  # (rows, joints) -> `_buffers`

  def joint_velocity(self, q, tip_pos, jac_pos, target_pos, target_vel=None,
                     tip_axis=None, jac_rot=None, target_axis=None):
    """Joint velocities for one control step.

    Args:
      q: (n,) joint angles, rad.
      tip_pos: (3,) tip position, m.
      jac_pos: (3, n) positional Jacobian of the tip.
      target_pos: (3,) where the tip should be, m.
      target_vel: (3,) the target's velocity, m/s (fed forward), or None.
      tip_axis, jac_rot, target_axis: the pen axis (3,), the rotational
        Jacobian (3, n) and the desired axis (3,); all or none.

    Returns:
      (n,) joint velocities, rad/s.
    """
    jacobian = jac_pos if target_axis is None else np.concatenate((jac_pos, jac_rot))
    return self.tracking_velocity(q, tip_pos, jacobian, target_pos, target_vel, tip_axis,
                                  target_axis)

  def tracking_velocity(self, q, tip_pos, jacobian, target_pos, target_vel=None,
                        tip_axis=None, target_axis=None):
    """`joint_velocity` with the Jacobians stacked: (6, n), positional rows then rotational.

    (Or (3, n), positional only, without an axis target.) The controller's step: MuJoCo
    writes both Jacobians into one such array.
    """
    # The task-space error in plain floats: a handful of numbers, each step.
    gain = self.position_gain_per_s
    (px, py, pz), (tx, ty, tz) = tip_pos.tolist(), target_pos.tolist()
    vx, vy, vz = (0.0, 0.0, 0.0) if target_vel is None else target_vel.tolist()
    error = [vx + gain * (tx - px), vy + gain * (ty - py), vz + gain * (tz - pz)]
    if target_axis is None:
      rows = 3
      _, stacked, transposed = self._buffers(rows, len(q))
      transposed[:] = jacobian[:3].T
    else:
      # Two rows, along directions normal to the pen: they span what
      # P = I - a a^T keeps, so the least-squares problem is P's, and J stays
      # full-rank away from singularities.
      (ax, ay, az), (bx, by, bz) = tip_axis.tolist(), target_axis.tolist()
      basis = _normal_rows(ax, ay, az)
      n0, n1, n2, m0, m1, m2 = basis
      k = self.axis_gain_per_s
      turn = (k * (ay * bz - az * by), k * (az * bx - ax * bz), k * (ax * by - ay * bx))
      error += [n0 * turn[0] + n1 * turn[1] + n2 * turn[2],
                m0 * turn[0] + m1 * turn[1] + m2 * turn[2]]
      rows = 5
      select, stacked, transposed = self._buffers(rows, len(q))
      _PACK_NORMAL(select, _NORMAL_OFFSET, *basis)
      jacobian.T.dot(select.T, out=transposed)  # J^T = [J_p ; N J_r]^T
    # Both inverses from one product: [J^T ; lambda I]'s Gram matrix is the damped
    # J J^T + lambda^2 I, for the task; less the damping but a vanishing one, it gives
    # the exact null-space projector I - J+ J. (`dot` rather than `@`: for these small
    # arrays numpy's call costs more than the sums.)
    damped = stacked.T.dot(stacked)
    undamped = damped - self._undamping[rows]
    posture = self.rest_pose - q  # times K_n, in place: with the default 1 not at all (x 1.0 is x)
    if self.posture_gain_per_s != 1.0:
      posture *= self.posture_gain_per_s
    # `_spd_solve`'s Cholesky solves, inline and in place (each symmetric matrix passed as
    # its transpose, Fortran's order, so LAPACK takes it without a copy): they run every step.
    _, task, info = _DPOSV(damped.T, error, 0, 1)
    _, null, null_info = _DPOSV(undamped.T, posture.dot(transposed), 0, 1, 1)
    if info or null_info:  # not positive definite, at a singularity: the matrices anew
      damped = stacked.T.dot(stacked)
      task = _spd_solve(damped, error)
      null = _spd_solve(damped - self._undamping[rows], posture.dot(transposed))
    return transposed.dot(task - null) + posture  # J^T (task - null)

  def _buffers(self, rows, joints):
    """(select, stacked, transposed) kept for a task of `rows` rows over `joints` joints.

    select: (5, 6) [I 0; 0 N], N the step's normal basis (with 5 rows); stacked:
    (joints + rows, rows) [J^T ; lambda I], and transposed: its J^T rows, a view.
    """
    buffers = self._scratch.get((rows, joints))
    if buffers is None:
      select = np.zeros((5, 6))
      select[:3, :3] = np.eye(3)
      stacked = np.zeros((joints + rows, rows))
      stacked[joints:] = self.damping * np.eye(rows)
      buffers = self._scratch[rows, joints] = select, stacked, stacked[:joints]
    return buffers


def _spd_solve(matrix, rhs):
  """x with `matrix` x = `rhs`, for a symmetric positive definite matrix.

  LAPACK's Cholesky solve called directly: the controller solves two 5 x 5
  systems every step, where `np.linalg.solve`'s checks cost three times the
  solve. A matrix that is not positive definite (an undamped system at a
  singularity) gets the least-squares solution.
  """
  _, solution, info = _DPOSV(matrix, rhs)
  if info:
    return np.linalg.lstsq(matrix, rhs, rcond=None)[0]
  return solution


def _normal_basis(axis):
  """(2, 3): two orthonormal directions normal to the unit vector `axis`
  (Duff et al. 2017, "Building an orthonormal basis, revisited")."""
  rows = _normal_rows(*axis.tolist())
  return np.array((rows[:3], rows[3:]))


def _normal_rows(x, y, z):
  """`_normal_basis` of the unit vector (x, y, z), its two rows as six floats."""
  sign = 1.0 if z >= 0 else -1.0
  a = -1.0 / (sign + z)
  b = x * y * a
  return 1.0 + sign * x * x * a, sign * b, -sign * x, b, sign + y * y * a, -y


def solve(kinematics, q_init, target_pos, target_axis=None, *, rest_pose,
          iterations=500, tolerance_m=1e-7):
  """Joint angles that put the tip at a target, near the rest pose.

  Iterates the same step as the controller, with gains that close the error
  in one step and light damping, until the tip is within `tolerance_m`.

  Args:
    kinematics: function q -> (tip_pos, jac_pos, tip_axis, jac_rot).
    q_init: (n,) starting guess, rad.
    target_pos: (3,) tip target, m.
    target_axis: (3,) pen-axis target, or None for position only.
    rest_pose: (n,) posture to stay near, rad.
    iterations: most steps to take.
    tolerance_m: position error at which to stop.

  Returns:
    (n,) joint angles.

  Raises:
    ValueError: if the target is not reached (outside the workspace).
  """
  rest_pose = np.asarray(rest_pose)
  # First settle the posture in the null space; damping then leaves a tiny
  # residual (of order lambda^2), which a few steps without posture remove.
  settle = DifferentialIK(damping=1e-3, position_gain_per_s=1.0, axis_gain_per_s=1.0,
                          posture_gain_per_s=0.2, rest_pose=rest_pose)
  polish = dataclasses.replace(settle, posture_gain_per_s=0.0)
  step, q = settle, np.array(q_init, dtype=float)
  for _ in range(iterations):
    tip_pos, jac_pos, tip_axis, jac_rot = kinematics(q)
    position_error = np.linalg.norm(target_pos - tip_pos)
    if step is polish and position_error < tolerance_m:
      return q
    dq = step.joint_velocity(q, tip_pos, jac_pos, target_pos, None, tip_axis, jac_rot,
                             target_axis)
    if step is settle and np.abs(dq).max() < 1e-9:
      step = polish
      continue
    # Trust region: a full Newton step far from the solution can overshoot.
    q = q + dq * min(1.0, 0.5 / max(np.abs(dq).max(), 1e-12))
  raise ValueError(f"inverse kinematics found no pose within {tolerance_m} m of the target "
                   f"{np.round(target_pos, 4).tolist()} (last error {position_error:.2e} m): "
                   "is it inside the arm's workspace?")


def pen_speed_limits(kinematics, q_start, points, joint_speed_radps, target_axis=None,
                     stride=10, newton_steps=2):
  """How fast the pen may go along a path before some joint reaches its speed limit.

  `joint_speed_radps` over the largest of `joint_rates` at each point.

  Args:
    kinematics, q_start, points, target_axis, stride, newton_steps: as for `joint_rates`.
    joint_speed_radps: the joints' speed limit, rad/s.

  Returns:
    ((N,) pen speed limits in m/s, (n,) joint angles at the path's end).
  """
  rates, q = joint_rates(kinematics, q_start, points, target_axis, stride, newton_steps)
  return joint_speed_radps / np.maximum(np.abs(rates).max(axis=1), 1e-12), q


def joint_rates(kinematics, q_start, points, target_axis=None, stride=10, newton_steps=2):
  """The joints' rates along a path per unit pen speed: dq/ds, rad per metre of path.

  Walks the path with the arm (a few Newton steps per sampled point, warm-started
  from the previous one), and at each sampled point takes the pseudo-inverse of
  the task Jacobian: the map from the pen's velocity and its axis's turn to
  joint rates. At every point of the path that map (interpolated between the
  sampled points) takes a unit pen velocity along the path (the pen axis held,
  and turning with the path where it is given per point) to joint rates: the
  pen at speed v moves the joints at v dq/ds (and accelerates them at
  dq/ds d2s/dt2 + d2q/ds2 v^2, `lookahead`).

  The map is interpolated, not the rates: the Jacobian changes slowly along the
  path, with the arm's pose, but the path's direction and the axis's turn can
  change within a stride (round a letter's bowl on a standing mug, where one
  direction costs the wrist ten times the other), and rates interpolated
  between samples would miss the peaks between them.

  Args:
    kinematics: function q -> (tip_pos, jac_pos, tip_axis, jac_rot).
    q_start: (n,) joint angles near the path's first point, rad.
    points: (N, 3) the path, m.
    target_axis: (3,) the pen axis held along the path, (N, 3) one per point,
      or None.
    stride: walk the arm to every `stride`-th point; the map is interpolated
      between them.
    newton_steps: position steps per sampled point.

  Returns:
    ((N, n) joint rates, rad/m, signed, (n,) joint angles at the path's end).
  """
  points = np.asarray(points, dtype=float)
  picked = np.unique(np.concatenate([np.arange(0, len(points), stride), [len(points) - 1]]))
  steps = np.gradient(points, axis=0)
  step_lengths = np.maximum(np.linalg.norm(steps, axis=1, keepdims=True), 1e-15)
  tangents = steps / step_lengths
  axes = None if target_axis is None else np.broadcast_to(target_axis, points.shape)
  # The held axis turns as the pen moves (along a curved surface's normal): at unit pen speed
  # it turns at a x da/ds, which the wrist must follow too (25 rad/m on a 4 cm bottle).
  turns = None if axes is None or np.ndim(target_axis) == 1 else np.cross(
      axes, np.gradient(axes, axis=0) / step_lengths)
  q = np.array(q_start, dtype=float)
  maps = []  # at each sampled point, (n, 3 or 6): joint rates of the pen's velocity (and turn)
  state = kinematics(q)
  for i in picked:
    held = None if axes is None else axes[i]
    for _ in range(newton_steps):
      jacobian, error = _task(*state, points[i], held)
      q = q + _least_norm(jacobian, error)
      state = kinematics(q)  # also the next point's first
    jacobian, _ = _task(*state, points[i], held)
    inverse = _least_norm(jacobian, np.eye(len(jacobian)))  # J+, (n, 3 or 5)
    if turns is not None:
      # The axis rows of `_task` are the turn in a basis normal to the axis; with that basis
      # folded in, the map takes the turn itself, so it interpolates across a change of basis.
      inverse = np.concatenate((inverse[:, :3], inverse[:, 3:] @ _normal_basis(state[2])), axis=1)
    maps.append(inverse[:, :3] if turns is None else inverse)
  wanted = tangents if turns is None else np.concatenate((tangents, turns), axis=1)
  rates = np.einsum("pij,pj->pi", _interpolated(np.array(maps), picked, len(points)), wanted)
  return rates, q


def _interpolated(values, at, count):
  """(count, ...) `values` given at the increasing indices `at`, linear in the index between."""
  if len(at) == 1:
    return np.broadcast_to(values[0], (count, *values.shape[1:]))
  index = np.arange(count)
  k = np.clip(np.searchsorted(at, index, side="right") - 1, 0, len(at) - 2)
  fraction = ((index - at[k]) / (at[k + 1] - at[k])).reshape(-1, *[1] * (values.ndim - 1))
  return values[k] + fraction * (values[k + 1] - values[k])


def _least_norm(jacobian, task_vector):
  """J+ v for a wide J of full row rank: J^T (J J^T)^-1 v, damped by a vanishing amount.

  The same as the pseudo-inverse away from singularities (where planned
  paths stay), from one small solve instead of an SVD.
  """
  gram = jacobian @ jacobian.T
  gram[np.diag_indices_from(gram)] += _NULL_SPACE_DAMPING
  return jacobian.T @ _spd_solve(gram, task_vector)


def _task(tip, jac_pos, axis, jac_rot, target_pos, target_axis):
  """The stacked task Jacobian and its error: position, and the axis if one is held."""
  if target_axis is None:
    return jac_pos, target_pos - tip
  normal = _normal_basis(axis)  # the same two rows as `DifferentialIK.joint_velocity`
  return (np.concatenate((jac_pos, normal @ jac_rot)),
          np.concatenate((target_pos - tip, normal @ np.cross(axis, target_axis))))
