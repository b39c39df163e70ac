"""The generated spherical cap mesh, and the cap re-curved for a radius change."""

import numpy as np

import robowriter_dmc
from robowriter_dmc import surfaces
from robowriter_dmc.entities import sphere_cap
from robowriter_dmc.physical import offset as offset_lib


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


def test_a_radius_change_re_curves_the_mesh_in_the_model_and_in_what_renders():
  env = robowriter_dmc.load("sphere_text", task_kwargs=dict(text="Hi"))
  env.reset()
  physics, task = env.physics, env.task
  prop = task._prop  # pylint: disable=protected-access
  before = physics.render(120, 160, camera_id="overview")  # the GL context holds the mesh now
  deeper = offset_lib.SurfaceOffset(dr_m=-0.05)
  prop.place(physics, deeper, task.area.centre)
  physics.forward()
  moved = deeper.moved(task.surface, task.area.centre)
  np.testing.assert_allclose(moved.signed_distance(_world_vertices(physics)), 0.0, atol=1e-6)
  # Seen re-curved (the body did not move), as a new context made from the model now sees it.
  after = physics.render(120, 160, camera_id="overview")
  assert (after != before).any()
  fresh = physics.copy(share_model=False)
  np.testing.assert_array_equal(after, fresh.render(120, 160, camera_id="overview"))
  fresh.free()
  # Back to no radius change, the nominal cap again.
  prop.place(physics, offset_lib.SurfaceOffset(), task.area.centre)
  physics.forward()
  np.testing.assert_allclose(task.surface.signed_distance(_world_vertices(physics)), 0.0,
                             atol=1e-6)
  np.testing.assert_array_equal(physics.render(120, 160, camera_id="overview"), before)


def _world_vertices(physics, name="sphere_cap/cap"):
  """The cap mesh's top vertices in the world, as the physics holds them."""
  start = physics.named.model.mesh_vertadr[name]
  top = physics.model.mesh_vert[start:start + physics.named.model.mesh_vertnum[name] // 2]
  rotation = physics.named.data.geom_xmat[name].reshape(3, 3)
  return top @ rotation.T + physics.named.data.geom_xpos[name]
