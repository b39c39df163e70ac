"""The cylinder: closed-form hits outside and in, normals, its writable label."""

from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
import numpy as np
import pytest

from robowriter_dmc.planning import surfaces

_R = 0.04
_BOTTLE = dict(centre=(0.0, 0.35, 0.06), axis="x", radius_m=_R)  # lying across the desk
_uv = hnp.arrays(np.float64, (20, 2), elements=st.floats(-1, 1, allow_nan=False))


@pytest.mark.parametrize("convex", [True, False])
@given(uv=_uv)
def test_a_bottle_projected_down_is_the_circle_formula(convex, uv):
  bottle = surfaces.Cylinder(**_BOTTLE, convex=convex)
  uv = uv * [0.1, 0.999 * _R] + [0.0, 0.35]
  points = bottle.project(uv)
  np.testing.assert_array_equal(points[:, :2], uv)  # straight down keeps (x, y)
  side = 1 if convex else -1  # the top of the bottle, or the trough's floor
  np.testing.assert_allclose(points[:, 2], 0.06 + side * np.sqrt(_R**2 - (uv[:, 1] - 0.35)**2),
                             atol=1e-12)
  np.testing.assert_allclose(bottle.signed_distance(points), 0.0, atol=1e-12)
  normals = bottle.normal(points)
  np.testing.assert_allclose(np.linalg.norm(normals, axis=1), 1.0)
  assert np.all(normals[:, 2] > 0)  # the pen's side is up, outside and in
  assert np.all(normals[:, 0] == 0)  # across the axis


def test_a_standing_mug_seen_from_the_robot_is_hit_on_its_near_side():
  toward = surfaces.Projection((0, 1, 0))
  mug = surfaces.Cylinder((0.05, 0.45, 0.1), "z", _R, length_m=0.08, projection=toward)
  uv = np.array([[0.05, 0.1], [0.07, 0.12], [0.02, 0.08]])
  points = mug.project(uv)
  np.testing.assert_allclose(points[:, [0, 2]], uv, atol=1e-15)  # u = x, v = z
  np.testing.assert_allclose(points[:, 1], 0.45 - np.sqrt(_R**2 - (uv[:, 0] - 0.05)**2))
  assert np.all(mug.normal(points)[:, 1] < 0)  # toward the robot
  u0, v0, u1, v1 = mug.writable_region()
  np.testing.assert_allclose([u0, u1], 0.05 + np.array([-1, 1]) * _R * np.sin(np.pi / 3))
  np.testing.assert_allclose([v0, v1], [0.06, 0.14])


@pytest.mark.parametrize("convex", [True, False])
def test_points_off_the_surface_and_the_per_step_forms_agree(convex):
  bottle = surfaces.Cylinder(**_BOTTLE, convex=convex)
  on = bottle.project([[0.02, 0.36], [-0.05, 0.33], [0.0, 0.35]])
  normals = bottle.normal(on)
  np.testing.assert_allclose(bottle.signed_distance(on + 0.003 * normals), 0.003, atol=1e-12)
  np.testing.assert_allclose(bottle.signed_distance(on - 0.002 * normals), -0.002, atol=1e-12)
  # Outside, a point keeps its normal along it; inside, along its ray (the way the pen lifts).
  away = normals if convex else -bottle.projection.d
  for point, normal in zip(on + 0.001 * away, normals):
    np.testing.assert_allclose(bottle.normal_at(point), normal, atol=1e-12)
    assert bottle.signed_distance(point) > 0.0
  np.testing.assert_allclose(bottle.project_point(0.02, 0.36), on[0], atol=1e-15)


def test_a_pen_lifted_out_of_a_trough_keeps_its_axis_and_stays_clear_of_it():
  # Lifted 5 cm along its ray from the bottom of a 4 cm trough, the pen passes the axis: the
  # radius there points the other way, and so would the pen along the normal, upside down.
  trough = surfaces.Cylinder(**_BOTTLE, convex=False)
  on = trough.project([[0.02, 0.34], [-0.05, 0.37]])
  lifted = on[:, None, :] - np.linspace(0.0, 0.05, 11)[None, :, None] * trough.projection.d
  for path, normal in zip(lifted, trough.normal(on)):
    np.testing.assert_allclose(trough.normal(path), np.broadcast_to(normal, path.shape),
                               atol=1e-12)
    distance = trough.signed_distance(path)
    # Out of the trough's open top it is ever farther from the side: lifting is not going in.
    assert distance[0] == pytest.approx(0.0, abs=1e-12) and np.all(np.diff(distance) > 0)
    np.testing.assert_allclose([trough.signed_distance(p) for p in path], distance, atol=1e-12)


@pytest.mark.parametrize("convex", [True, False])
def test_the_writable_label_is_where_the_side_faces_the_pen_within_the_limit(convex):
  bottle = surfaces.Cylinder(**_BOTTLE, convex=convex, length_m=0.15)
  u0, v0, u1, v1 = bottle.writable_region()
  np.testing.assert_allclose([u0, v0, u1, v1],
                             [-0.075, 0.35 - _R * np.sin(np.pi / 3), 0.075,
                              0.35 + _R * np.sin(np.pi / 3)])
  edge = bottle.project([[0.0, v1], [0.0, v0]])
  np.testing.assert_allclose(np.degrees(bottle.steepness_rad(edge)),
                             surfaces.MAX_STEEPNESS_DEG)
  sampled = surfaces.writable_region(bottle, (-0.1, 0.3, 0.1, 0.4), 0.001)
  np.testing.assert_allclose(sampled, (u0, v0, u1, v1), atol=0.001)


def test_bad_cylinders_and_misses_are_value_errors_saying_how_far():
  bottle = surfaces.Cylinder(**_BOTTLE)
  with pytest.raises(ValueError, match=r"0.0100 m off the cylinder.*radius 0.04"):
    bottle.project([[0.0, 0.35], [0.0, 0.35 + _R + 0.01]])
  with pytest.raises(ValueError, match=r"0.0200 m beyond the cylinder's end.*0.2 m along x"):
    bottle.project([[0.12, 0.35]])
  with pytest.raises(ValueError, match="along the cylinder's axis"):
    surfaces.Cylinder(**_BOTTLE, projection=surfaces.Projection((1, 0, 0)))
  with pytest.raises(ValueError, match="axis is 'x', 'y' or 'z'"):
    surfaces.Cylinder((0, 0, 0), axis="w")
  with pytest.raises(ValueError, match="radius must be positive"):
    surfaces.Cylinder((0, 0, 0), radius_m=0.0)
  with pytest.raises(ValueError, match="length must be positive"):
    surfaces.Cylinder((0, 0, 0), length_m=-1)
  with pytest.raises(ValueError, match="centre must be three"):
    surfaces.Cylinder((0, 0))
  oblique = surfaces.Cylinder(**_BOTTLE, projection=surfaces.Projection((0.3, 0, -1)))
  with pytest.raises(ValueError, match="measures.writable_region"):
    oblique.writable_region()
  assert bottle.max_curvature_per_m == pytest.approx(25.0)


@pytest.mark.parametrize("convex", [True, False])
def test_the_per_step_forms_agree_with_the_vector_ones_anywhere_at_a_slant(convex):
  bottle = surfaces.Cylinder(**_BOTTLE, convex=convex,
                             projection=surfaces.Projection((0.0, 0.5, -1.0)))
  points = np.asarray(bottle.centre) + np.random.default_rng(3).uniform(-0.08, 0.08, (300, 3))
  np.testing.assert_allclose([bottle.signed_distance(p) for p in points],
                             bottle.signed_distance(points), atol=1e-15)
  np.testing.assert_allclose([bottle.normal_at(p) for p in points], bottle.normal(points),
                             atol=1e-15)
