"""The episode's plan helpers: the pen axis wanted along the path, and the moves in joint space."""

import numpy as np
import pytest

from robowriter_dmc.planning import episode
from robowriter_dmc.planning import surfaces
from robowriter_dmc.robots import ur5e


@pytest.mark.parametrize("surface", [
    surfaces.Plane(0.1),
    surfaces.Sphere.through((0, 0.35, 0.1)),
    surfaces.Sphere.through((0, 0.35, 0.1), convex=True)], ids=["plane", "concave", "convex"])
@pytest.mark.parametrize("pen_mode", ["vertical", "normal"])
def test_the_one_point_pen_axis_is_the_paths(surface, pen_mode):
  points = surface.project(np.array([[0.2, 0.3], [-0.3, 0.5], [0.0, 0.35]])) + [0, 0, 0.004]
  axes = np.broadcast_to(episode.pen_axes(pen_mode, surface, points), points.shape)
  np.testing.assert_allclose(np.linalg.norm(axes, axis=1), 1.0)
  if pen_mode == "vertical":
    np.testing.assert_array_equal(axes, np.tile([0.0, 0.0, -1.0], (3, 1)))
  else:  # into the surface
    np.testing.assert_allclose(axes, -surface.normal(points), atol=1e-15)
    assert isinstance(surface, surfaces.Plane) or np.ptp(axes[:, 0]) > 0.1
  for point, axis in zip(points, axes):  # per step, the same axis from one point
    np.testing.assert_allclose(episode.pen_axes(pen_mode, surface, point), axis, atol=1e-12)


@pytest.mark.parametrize("distance", [3.3, 0.2])  # cruising at the speed limit, and too short
def test_the_approach_is_time_optimal_in_joint_space(distance):
  q_end = ur5e.START_POSE + distance * np.array([0.1, -0.3, 1.0, 0.0, -0.5, 0.0])
  move = episode._joint_move(ur5e.START_POSE, q_end)  # noqa: SLF001
  speed, accel = episode.JOINT_MOVE_SPEED_RADPS, episode.JOINT_MOVE_ACCEL_RADPS2
  fastest = (distance / speed + speed / accel if distance >= speed**2 / accel
             else 2 * np.sqrt(distance / accel))
  # The fastest joint's bang-coast-bang, and the smoothing's two moving averages.
  assert fastest <= move.duration_s <= fastest + 2 * episode._JOINT_SMOOTHING_S + 0.004  # noqa: SLF001
  t = np.arange(0.0, move.duration_s, 0.002)
  samples = [move.at(ti) for ti in t]
  velocity = np.array([s.joint_vel for s in samples])
  acceleration = np.array([s.joint_acc for s in samples])
  assert np.abs(velocity).max() <= speed * (1 + 1e-9)
  assert np.abs(acceleration).max() <= accel * (1 + 1e-6)
  np.testing.assert_allclose(samples[-1].joint_pos, q_end, atol=1e-3)
