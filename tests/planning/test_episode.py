"""The episode's plan helpers: the pen axis wanted along the path, and the moves in joint space."""

import numpy as np
import pytest

from robowriter_dmc.planning import episode
from robowriter_dmc.planning import geometry
from robowriter_dmc.planning import ik
from robowriter_dmc.planning import lookahead
from robowriter_dmc.planning import surfaces
from robowriter_dmc.planning.surfaces import shapes
from robowriter_dmc.robots import ur5e
from tests import ur5e_dh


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


def _hop_over_a_vase():
  """A standing vase written level (along +y, as `mesh_prop.resting_on` stands it), and a
  pen-up hop over it as `plan.plan_strokes` makes one: 5 cm up off one stroke's end, across
  3.6 cm of its belly and down onto the next stroke's start, every 0.5 mm."""
  vase = surfaces.MeshSurface.from_trimesh(
      shapes.vase(), position=(0.0, 0.5, 0.15),
      projection=surfaces.Projection(direction=(0.0, 1.0, 0.0)))
  end_uv, start_uv = np.array([0.018, 0.21]), np.array([-0.018, 0.203])
  up = 0.05 * surfaces.projection.lift_direction(vase)
  end, start = vase.project(np.stack([end_uv, start_uv]))
  pieces = [np.stack([end, end + up]),
            vase.project(geometry.resample(np.stack([end_uv, start_uv]), 0.0005)) + up,
            np.stack([start + up, start])]
  pieces = [geometry.resample(p, 0.0005) for p in pieces]
  (hop, _), = lookahead.BlendedTiming().moves(pieces, False, 0.0005)
  return vase, hop


def test_the_pen_axis_along_a_hop_over_a_mesh_is_the_one_the_arm_is_planned_for():
  # The joint-speed caps are planned on the path's axes, the controller follows the one
  # point's. Off a faceted mesh the closest point's normal turns in bursts (it keeps to an
  # edge's over the wedge of space nearest the edge, then sweeps across a face's), and the
  # per-step field's form of it another way: 1.5 degrees apart, the field's turning where
  # the path's paused, and the wrist went 40% over its cap (3.3 rad/s on a hop over the vase).
  vase, hop = _hop_over_a_vase()
  path = episode.pen_axes("normal", vase, hop)
  steps = np.array([episode.pen_axes("normal", vase, point) for point in hop])
  assert np.degrees(np.arccos(np.clip((path * steps).sum(axis=1), -1, 1))).max() < 0.01
  q = ik.solve(ur5e_dh.kinematics, ur5e.LEVEL_REST_POSE, hop[0], path[0],
               rest_pose=ur5e.LEVEL_REST_POSE)
  planned, _ = ik.pen_speed_limits(ur5e_dh.kinematics, q, hop, np.pi, path, stride=1)
  followed, _ = ik.pen_speed_limits(ur5e_dh.kinematics, q, hop, np.pi, steps, stride=1)
  np.testing.assert_allclose(followed, planned, rtol=0.03)


def test_the_pen_axis_off_a_mesh_is_the_normal_under_it_along_the_projection():
  vase, hop = _hop_over_a_vase()
  on = hop[[0, -1]]
  lift = np.linspace(0.0, 0.05, 11)[:, None] * surfaces.projection.lift_direction(vase)
  for point, normal in zip(on, vase.normal(on)):  # the same as the pen lifts along the ray
    np.testing.assert_allclose(episode.pen_axes("normal", vase, point + lift),
                               np.tile(-normal, (len(lift), 1)), atol=1e-9)
    for lifted in point + lift:
      np.testing.assert_allclose(episode.pen_axes("normal", vase, lifted), -normal, atol=1e-3)
  moved = surfaces.Shifted(vase, (0.002, -0.01, 0.003))  # a jittered mesh: the same, carried
  np.testing.assert_allclose(episode.pen_axes("normal", moved, hop + moved.shift_m),
                             episode.pen_axes("normal", vase, hop), atol=1e-9)
  np.testing.assert_allclose(episode.pen_axes("normal", moved, hop[70] + moved.shift_m),
                             episode.pen_axes("normal", vase, hop[70]), atol=1e-9)
