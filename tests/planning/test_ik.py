"""Damped least squares with null-space posture, on a MuJoCo-free UR5e."""

from hypothesis import given
from hypothesis import strategies as st
import numpy as np
import pytest

from robowriter_dmc.planning import ik
from robowriter_dmc.planning import surfaces
from robowriter_dmc.robots import ur5e
from tests import ur5e_dh

_DOWN = np.array([0.0, 0.0, -1.0])
_reachable = st.tuples(st.floats(-0.45, 0.45), st.floats(0.22, 0.58), st.floats(0.1, 0.2))


def test_the_dh_helper_has_the_pen_pointing_down_at_the_rest_pose():
  _, _, axis, _ = ur5e_dh.kinematics(ur5e.REST_POSE)
  np.testing.assert_allclose(axis, _DOWN, atol=1e-3)


@given(_reachable)
def test_solve_reaches_targets_in_the_writing_area_with_the_pen_down(target):
  q = ik.solve(ur5e_dh.kinematics, ur5e.REST_POSE, np.array(target), _DOWN,
               rest_pose=ur5e.REST_POSE)
  tip, _, axis, _ = ur5e_dh.kinematics(q)
  np.testing.assert_allclose(tip, target, atol=1e-7)
  np.testing.assert_allclose(axis, _DOWN, atol=1e-6)


def test_solve_says_when_a_target_is_out_of_reach():
  with pytest.raises(ValueError, match="workspace"):
    ik.solve(ur5e_dh.kinematics, ur5e.REST_POSE, np.array([1.5, 0.0, 0.1]), _DOWN,
             rest_pose=ur5e.REST_POSE)


def _closed_loop(controller, q, target, steps, dt=0.002):
  for _ in range(steps):
    tip, jac_pos, axis, jac_rot = ur5e_dh.kinematics(q)
    q = q + dt * controller.joint_velocity(q, tip, jac_pos, target, None, axis, jac_rot, _DOWN)
  return q


@pytest.mark.parametrize("damping", [0.1, 0.01])
def test_differential_ik_converges_on_a_reachable_target(damping):
  controller = ik.DifferentialIK(ur5e.REST_POSE, damping=damping, position_gain_per_s=50.0)
  target = np.array([0.2, 0.4, 0.12])
  q = _closed_loop(controller, ur5e.REST_POSE.copy(), target, steps=1000)
  tip, _, axis, _ = ur5e_dh.kinematics(q)
  np.testing.assert_allclose(tip, target, atol=1e-6)
  np.testing.assert_allclose(axis, _DOWN, atol=1e-5)


def _track_line(controller, feed_forward, speed_mps=0.1, steps=500, dt=0.002):
  start = np.array([0.1, 0.4, 0.1])
  velocity = np.array([speed_mps, 0.0, 0.0])
  q = ik.solve(ur5e_dh.kinematics, ur5e.REST_POSE, start, _DOWN, rest_pose=ur5e.REST_POSE)
  errors = []
  for k in range(1, steps):
    target = start + velocity * k * dt
    tip, jac_pos, axis, jac_rot = ur5e_dh.kinematics(q)
    q = q + dt * controller.joint_velocity(q, tip, jac_pos, target,
                                           velocity if feed_forward else None, axis, jac_rot,
                                           _DOWN)
    errors.append(np.linalg.norm(ur5e_dh.kinematics(q)[0] - target))
  return max(errors)


def test_feeding_the_velocity_forward_tracks_a_moving_target():
  controller = ik.DifferentialIK(ur5e.REST_POSE, position_gain_per_s=50.0)
  with_feed_forward = _track_line(controller, True)
  assert with_feed_forward < 0.2 * _track_line(controller, False)
  assert with_feed_forward < 2e-4


def test_the_posture_task_leaves_the_tip_still():
  # Only posture: the tip is on target with zero velocity, the arm is away from rest.
  controller = ik.DifferentialIK(ur5e.REST_POSE, posture_gain_per_s=5.0)
  q = ik.solve(ur5e_dh.kinematics, ur5e.REST_POSE + 0.3, np.array([0.0, 0.4, 0.1]), _DOWN,
               rest_pose=ur5e.REST_POSE + 0.3)
  tip, jac_pos, axis, jac_rot = ur5e_dh.kinematics(q)
  dq = controller.joint_velocity(q, tip, jac_pos, tip, None, axis, jac_rot, _DOWN)
  assert np.abs(dq).max() > 1e-3  # the posture does move the arm...
  np.testing.assert_allclose(jac_pos @ dq, 0.0, atol=1e-9)  # ...but not the tip
  spin_free = np.eye(3) - np.outer(axis, axis)
  np.testing.assert_allclose(spin_free @ jac_rot @ dq, 0.0, atol=1e-9)  # nor the pen axis


def test_damping_shrinks_the_step():
  q = ur5e.REST_POSE
  tip, jac_pos, _, _ = ur5e_dh.kinematics(q)
  target = tip + np.array([0.001, 0, 0])
  steps = [ik.DifferentialIK(ur5e.REST_POSE, damping=lam, posture_gain_per_s=0.0,
                             position_gain_per_s=1.0).joint_velocity(q, tip, jac_pos, target)
           for lam in (0.0, 0.1, 1.0)]
  norms = [np.linalg.norm(s) for s in steps]
  assert norms[0] > norms[1] > norms[2]
  np.testing.assert_allclose(jac_pos @ steps[0], target - tip, atol=1e-12)


def _bowl_on_a_mug(radius_m=0.004):
  """A letter's bowl, a circle laid out on a standing 4 cm mug's side (as `bottle.resting_on`
  stands it, written level along +y), every 0.5 mm; and the pen axis into the side there."""
  mug = surfaces.Cylinder(centre=(0.0, 0.5, 0.2), axis="z", radius_m=0.04, length_m=0.1,
                          projection=surfaces.Projection(direction=(0.0, 1.0, 0.0)))
  theta = np.linspace(0.0, 2 * np.pi, int(2 * np.pi * radius_m / 0.0005) + 1)
  points = mug.project(np.column_stack([radius_m * np.cos(theta), 0.2 + radius_m * np.sin(theta)]))
  return points, -mug.normal(points)


def test_pen_speed_limits_hold_between_the_points_the_arm_is_walked_to():
  # Round the mug the wrist turns with the normal (25 rad/m) and the flange swings 16 cm out,
  # up it neither: the limit changes several times over within a stride of 10 points (5 mm),
  # and one interpolated between the walked points would miss its dips.
  points, axes = _bowl_on_a_mug()
  q = ik.solve(ur5e_dh.kinematics, ur5e.LEVEL_REST_POSE, points[0], axes[0],
               rest_pose=ur5e.LEVEL_REST_POSE)
  sampled, _ = ik.pen_speed_limits(ur5e_dh.kinematics, q, points, np.pi, axes)
  everywhere, _ = ik.pen_speed_limits(ur5e_dh.kinematics, q, points, np.pi, axes, stride=1)
  assert everywhere.max() > 3 * everywhere.min()  # the direction does matter here
  np.testing.assert_allclose(sampled, everywhere, rtol=0.05)
