"""The generated spherical cap mesh."""

import numpy as np

from robowriter_dmc import surfaces
from robowriter_dmc.entities import sphere_cap


def test_cap_top_lies_on_the_sphere_and_the_shell_is_closed():
  sphere = surfaces.Sphere.through((0.0, 0.35, 0.1))
  vertices, faces = sphere_cap.cap_mesh(sphere, (-0.5, 0.1, 0.5, 0.6), 0.004, grid=(11, 7))
  top = vertices[:77]
  np.testing.assert_allclose(sphere.signed_distance(top), 0.0, atol=1e-12)
  np.testing.assert_allclose(sphere.signed_distance(vertices[77:]), -0.004, atol=1e-12)
  # Closed: every edge is shared by exactly two triangles.
  edges = np.sort(np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]]), axis=1)
  _, counts = np.unique(edges, axis=0, return_counts=True)
  assert np.all(counts == 2)
