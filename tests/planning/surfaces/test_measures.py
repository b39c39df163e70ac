"""The chord's sag, the pen axis's turn and the sampled writable region."""

import numpy as np
import pytest

from robowriter_dmc.planning import surfaces
from robowriter_dmc.planning.surfaces import measures


@pytest.mark.parametrize("convex", [True, False])
def test_a_chord_on_the_cylinder_leaves_it_by_the_sag_bound(convex):
  bottle = surfaces.Cylinder((0.0, 0.35, 0.06), "x", 0.04, convex=convex)
  bound = surfaces.chord_sag_m(0.002, bottle.max_curvature_per_m)
  assert bound == pytest.approx(0.002**2 / (8 * 0.04))  # notebook 03's h^2/8R
  ends = bottle.project([[0.0, 0.35], [0.0, 0.35 + 0.002]])  # a chord of about 2 mm round it
  chord_m = np.linalg.norm(ends[1] - ends[0])
  sag = bottle.signed_distance(ends.mean(axis=0))
  assert abs(sag) == pytest.approx(surfaces.chord_sag_m(chord_m, 25.0), rel=1e-3)
  assert (sag < 0) == convex  # it cuts into the outside, floats over the inside


def test_the_turn_of_a_circles_normals_is_one_over_its_radius():
  angle = np.linspace(0, 1, 101)
  points = 0.04 * np.column_stack([np.cos(angle), np.sin(angle), 0 * angle])
  turn = surfaces.normal_turn_deg_per_mm(points / 0.04, points)
  np.testing.assert_allclose(turn, np.degrees(1 / 0.04) / 1000, rtol=1e-4)


def test_thelargest_rectangle_is_found():
  mask = np.zeros((6, 8), dtype=bool)
  mask[1:4, 2:7] = True
  mask[5, :] = True  # a longer, thinner one: 8 against 15
  assert measures.largest_rectangle(mask) == (1, 2, 3, 6)
  assert measures.largest_rectangle(np.zeros((3, 3), dtype=bool)) is None


def test_no_writable_node_is_a_value_error():
  bottle = surfaces.Cylinder((0.0, 0.35, 0.06), "x", 0.04)
  with pytest.raises(ValueError, match="no part of the surface"):
    surfaces.writable_region(bottle, (0.0, 0.5, 0.05, 0.6), 0.01)
