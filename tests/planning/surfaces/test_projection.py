"""The projection frame: its axes, the inverse, the checks of project_along."""

from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
import numpy as np
import pytest

from robowriter_dmc.planning import layout as layout_lib
from robowriter_dmc.planning import plan as plan_lib
from robowriter_dmc.planning import surfaces
from robowriter_dmc.planning.surfaces import projection as projection_lib

_directions = hnp.arrays(np.float64, 3, elements=st.floats(-1, 1, allow_nan=False)).filter(
    lambda d: np.linalg.norm(d) > 1e-3)
_uvt = hnp.arrays(np.float64, (10, 3), elements=st.floats(-0.5, 0.5, allow_nan=False))


def test_straight_down_is_todays_layout():
  down = surfaces.Projection()
  assert down == surfaces.DOWN and down.is_down
  np.testing.assert_array_equal(down.axes, [[1, 0, 0], [0, 1, 0], [0, 0, -1]])
  uv = np.array([[0.1, 0.35], [-0.2, 0.5]])
  np.testing.assert_array_equal(down.to_world(uv), [[0.1, 0.35, 0.0], [-0.2, 0.5, 0.0]])
  np.testing.assert_array_equal(down.to_layout([[0.1, 0.35, 0.1]]), [[0.1, 0.35, -0.1]])


def test_looking_at_a_standing_mug_reads_left_to_right_and_up_is_up():
  toward = surfaces.Projection((0, 2, 0))  # any length: kept as a unit vector
  assert toward.direction == (0.0, 1.0, 0.0)
  np.testing.assert_allclose(toward.axes, [[1, 0, 0], [0, 0, 1], [0, 1, 0]], atol=1e-15)


@given(d=_directions, uvt=_uvt)
def test_axes_are_orthonormal_and_the_inverse_round_trips(d, uvt):
  projection = surfaces.Projection(tuple(d), origin=(0.1, 0.3, 0.2))
  np.testing.assert_allclose(projection.axes @ projection.axes.T, np.eye(3), atol=1e-12)
  u, v, d = projection.axes
  np.testing.assert_allclose(np.cross(v, -d), u, atol=1e-12)  # (U, V, -d) right-handed
  points = projection.to_world(uvt[:, :2], uvt[:, 2])
  np.testing.assert_allclose(projection.to_layout(points), uvt, atol=1e-12)
  # Moving along the ray keeps (u, v): it is what unrolled ink reads.
  moved = projection.to_layout(points + 0.05 * projection.d)
  np.testing.assert_allclose(moved[:, :2], uvt[:, :2], atol=1e-12)


@pytest.mark.parametrize("direction, match", [
    ((0, 0, 0), "non-zero"), ((0, np.nan, -1), "finite"), ((0, 1), "three"),
    ("down", "three"), ((0, np.inf, 1), "finite")])
def test_a_bad_direction_is_a_value_error_saying_what_is_accepted(direction, match):
  with pytest.raises(ValueError, match=match):
    surfaces.Projection(direction)


def test_steepness_is_the_angle_from_facing_the_pen_and_its_check_says_where():
  down = surfaces.DOWN
  normals = np.array([[0, 0, 1], [0, np.sin(0.5), np.cos(0.5)], [1, 0, 0]])
  np.testing.assert_allclose(down.steepness_rad(normals), [0, 0.5, np.pi / 2], atol=1e-12)
  down.check_steepness([[0, 0], [0, 0.1]], normals[:2], "cylinder")
  with pytest.raises(ValueError, match=r"cylinder is 90.0 degrees steep at layout point "
                     r"\(0.2000, 0.3000\).*60"):
    down.check_steepness([[0, 0], [0, 0.1], [0.2, 0.3]], normals, "cylinder")


_MUG = surfaces.Cylinder(centre=(0.0, 0.5, 0.2), axis="z", radius_m=0.04, length_m=0.1,
                         projection=surfaces.Projection((0.0, 1.0, 0.0)))


def test_points_on_the_layout_plane_are_xy_from_above_and_uv_along_another_projection():
  points = np.array([[0.01, 0.46, 0.18], [-0.02, 0.47, 0.22]])
  below = projection_lib.layout_points(surfaces.Plane(), points)
  assert np.array_equal(below, points[:, :2])  # from above: the very numbers, no arithmetic
  np.testing.assert_allclose(projection_lib.layout_points(_MUG, points), points[:, [0, 2]])
  np.testing.assert_array_equal(projection_lib.lift_direction(surfaces.Plane()), [0, 0, 1])
  np.testing.assert_array_equal(projection_lib.lift_direction(_MUG), [0, -1, 0])


def test_strokes_on_a_surface_written_level_lift_back_along_its_projection():
  area = layout_lib.WritingArea(x_min_m=-0.03, y_min_m=0.16, x_max_m=0.03, y_max_m=0.24,
                                margin_m=0.0, min_base_distance_m=0.0)
  moves = plan_lib.plan_strokes(layout_lib.layout_text("Hi", area), _MUG, lift_m=0.05)
  for move in moves:
    depth = _MUG.projection.to_layout(move.points)[:, 2] - _MUG.projection.to_layout(
        _MUG.project(projection_lib.layout_points(_MUG, move.points)))[:, 2]
    if move.pen_down:  # on the mug's side
      np.testing.assert_allclose(_MUG.signed_distance(move.points), 0.0, atol=1e-9)
    else:  # between it and 5 cm back toward the arm, never beyond
      assert (depth >= -0.05 - 1e-9).all() and (depth <= 1e-9).all()
  last = moves[-1].points
  np.testing.assert_allclose(last[-1] - last[0], [0.0, -0.05, 0.0], atol=1e-9)
