"""Plane and sphere: projection, normals, signed distance."""

from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
import numpy as np
import pytest

from robowriter_dmc.planning import layout
from robowriter_dmc.planning import surfaces

_AREA = layout.WritingArea()
_xy = hnp.arrays(np.float64, (20, 2), elements=st.floats(-0.5, 0.5, allow_nan=False))


@pytest.mark.parametrize("convex", [False, True])
@given(xy=_xy)
def test_sphere_projection_lands_on_the_sphere(convex, xy):
  xy = xy * [1.0, 0.5] + [0.0, 0.35]  # the writing area
  sphere = surfaces.Sphere.through((0.0, 0.35, 0.1), radius_m=1.3, convex=convex)
  points = sphere.project(xy)
  np.testing.assert_allclose(np.linalg.norm(points - sphere.centre, axis=1), 1.3, atol=1e-9)
  np.testing.assert_allclose(sphere.signed_distance(points), 0.0, atol=1e-9)
  np.testing.assert_array_equal(points[:, :2], xy)  # straight down: orthographic


def test_sphere_is_the_brief_formula_through_the_write_height_at_the_centre():
  concave = surfaces.Sphere.through((*_AREA.centre, 0.1), radius_m=1.3)
  convex = surfaces.Sphere.through((*_AREA.centre, 0.1), radius_m=1.3, convex=True)
  xy = np.array([[0.3, 0.5], [-0.4, 0.2]])
  r2 = ((xy - _AREA.centre)**2).sum(axis=1)
  np.testing.assert_allclose(concave.project(xy)[:, 2], 1.4 - np.sqrt(1.69 - r2))
  np.testing.assert_allclose(convex.project(xy)[:, 2], -1.2 + np.sqrt(1.69 - r2))
  np.testing.assert_allclose(concave.project(_AREA.centre)[0, 2], 0.1)
  np.testing.assert_allclose(convex.project(_AREA.centre)[0, 2], 0.1)
  # A bowl rises away from its centre, a ball falls away.
  assert np.all(concave.project(xy)[:, 2] > 0.1) and np.all(convex.project(xy)[:, 2] < 0.1)


@pytest.mark.parametrize("surface", [
    surfaces.Plane(0.1),
    surfaces.Sphere.through((0, 0.35, 0.1)),
    surfaces.Sphere.through((0, 0.35, 0.1), convex=True)], ids=["plane", "concave", "convex"])
def test_points_above_the_surface_are_positive_along_the_normal(surface):
  on = surface.project(np.array([[0.2, 0.3], [-0.3, 0.5], [0.0, 0.35]]))
  normals = surface.normal(on)
  np.testing.assert_allclose(np.linalg.norm(normals, axis=1), 1.0)
  assert np.all(normals[:, 2] > 0.9)  # the pen's side is up
  np.testing.assert_allclose(surface.signed_distance(on + 0.01 * normals), 0.01, atol=1e-9)
  np.testing.assert_allclose(surface.signed_distance(on - 0.002 * normals), -0.002, atol=1e-9)
  for point, normal in zip(on + 0.003 * normals, normals):  # the one-point form agrees
    np.testing.assert_allclose(surface.normal_at(point), normal, atol=1e-12)


def test_sphere_rejects_points_beyond_its_radius():
  with pytest.raises(ValueError, match="radius"):
    surfaces.Sphere.through((0, 0, 0), radius_m=0.2).project([[0.3, 0.0]])
  with pytest.raises(ValueError, match="radius"):
    surfaces.Sphere((0, 0, 0), radius_m=-1.0)
