"""The written part of a sphere: a thin spherical cap, generated as a mesh.

A sphere of 1.3 m radius would swallow the robot, so the scene shows only the
cap over the writing area, a shell `thickness_m` thick on the far side of the
written face. MuJoCo collides a mesh as its convex hull, which for the bowl
would fill it to its rim: the shell the fault watch collides with is built
again as convex tiles that lie within it (`cap_tiles`), invisible and
colliding with nothing in the physics.
"""

import math

from dm_control import mjcf
import mujoco
import numpy as np

from robowriter_dmc import dm_control_compat
from robowriter_dmc.entities import assets
from robowriter_dmc.entities import contact_patch
from robowriter_dmc.entities import surface_prop

# Vertices along x and y: at 1.3 m radius a 25 mm grid sags 60 um between
# vertices, far below what a picture shows.
_GRID = (41, 25)
# A tile's face toward the sphere's centre is concave (the bowl's written face, the ball's
# underside) and a convex tile's face there is flat: it lies up to this far inside the shell, m.
_TILE_SAG_M = 0.0015
_MAX_TILES_ALONG = 64


def cap_mesh(surface, bounds, thickness_m, grid=_GRID):
  """Vertices (V, 3) and triangles (F, 3) of a closed shell under a surface patch.

  Args:
    surface: a `surfaces.Sphere` (anything with `project` and `normal`).
    bounds: (x_min, y_min, x_max, y_max) of the patch, metres.
    thickness_m: shell thickness, away from the written side.
    grid: vertices along x and y.
  """
  nx, ny = grid
  x, y = np.meshgrid(np.linspace(bounds[0], bounds[2], nx), np.linspace(bounds[1], bounds[3], ny))
  top = surface.project(np.column_stack([x.ravel(), y.ravel()]))
  bottom = top - thickness_m * surface.normal(top)
  vertices = np.concatenate([top, bottom])
  index = np.arange(nx * ny).reshape(ny, nx)
  a, b, c, d = index[:-1, :-1], index[:-1, 1:], index[1:, 1:], index[1:, :-1]
  quads = np.stack([a, b, c, d], axis=-1).reshape(-1, 4)
  top_faces = np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]])
  bottom_faces = top_faces[:, ::-1] + nx * ny
  rim = np.concatenate([index[0, :], index[1:, -1], index[-1, -2::-1], index[-2:0:-1, 0]])
  rim_next = np.roll(rim, -1)
  side_faces = np.concatenate([np.stack([rim, rim + nx * ny, rim_next], axis=1),
                               np.stack([rim_next, rim + nx * ny, rim_next + nx * ny], axis=1)])
  return vertices, np.concatenate([top_faces, bottom_faces, side_faces])


def tile_grid(surface, bounds, thickness_m, max_sag_m=_TILE_SAG_M):
  """(nx, ny): the fewest tiles along x and y whose flat faces lie within `max_sag_m` of the sphere.

  Raises:
    ValueError: if no grid of up to `_MAX_TILES_ALONG` tiles along x does.
  """
  if not max_sag_m < thickness_m:
    raise ValueError(f"the tiles' sag ({max_sag_m} m) must be less than the shell's thickness "
                     f"({thickness_m} m)")
  aspect = (bounds[3] - bounds[1]) / (bounds[2] - bounds[0])
  for nx in range(1, _MAX_TILES_ALONG + 1):
    grid = (nx, max(1, math.ceil(nx * aspect)))
    _, cos_spread = _tile_rays(surface, bounds, grid)
    if _inner_radius(surface, thickness_m) * (1.0 / cos_spread.min() - 1.0) <= max_sag_m:
      return grid
  raise ValueError(f"{_MAX_TILES_ALONG} tiles along x do not follow a sphere of radius "
                   f"{surface.radius_m} m within {max_sag_m} m")


def cap_tiles(surface, bounds, thickness_m, grid):
  """(T, 8, 3) corners of convex tiles that together make the shell `cap_mesh` shows, less a sag.

  Each tile spans one cell of a `grid` = (nx, ny) over `bounds`: its four
  corners on the written face and the four a shell's thickness under them,
  each on the ray from the sphere's centre through the corner (neighbours
  share their side faces, the outer ones are the rim). The face toward the
  centre is concave, a tile's flat: its corners are pushed into the shell
  until the tile's flat face clears the sphere (`tile_grid` keeps that
  within `_TILE_SAG_M`), so no tile reaches out of the shell.
  """
  rays, cos_spread = _tile_rays(surface, bounds, grid)
  inner = _inner_radius(surface, thickness_m)
  radii = np.stack([inner / cos_spread, np.full(len(rays), inner + thickness_m)], axis=1)
  corners = rays[:, None, :, :] * radii[:, :, None, None] + np.asarray(surface.centre, float)
  return corners.reshape(len(rays), 8, 3)


def _inner_radius(surface, thickness_m):
  """The radius of the shell's face toward the centre (the bowl's written face), m."""
  return surface.radius_m - thickness_m if surface.convex else surface.radius_m


def _tile_rays(surface, bounds, grid):
  """(T, 4, 3) unit rays from the centre through each tile's corners, and (T,) the cosine of
  the widest angle between one and the tile's mean ray."""
  nx, ny = grid
  x, y = np.meshgrid(np.linspace(bounds[0], bounds[2], nx + 1),
                     np.linspace(bounds[1], bounds[3], ny + 1))
  top = surface.project(np.column_stack([x.ravel(), y.ravel()])).reshape(ny + 1, nx + 1, 3)
  rays = top - np.asarray(surface.centre, float)
  rays /= np.linalg.norm(rays, axis=-1, keepdims=True)
  rays = np.stack([rays[:-1, :-1], rays[:-1, 1:], rays[1:, 1:], rays[1:, :-1]], axis=2)
  rays = rays.reshape(-1, 4, 3)
  mean = rays.sum(axis=1)
  mean /= np.linalg.norm(mean, axis=1, keepdims=True)
  return rays, np.einsum("tkc,tc->tk", rays, mean).min(axis=1)


class SphereCap(surface_prop.SurfaceProp):
  """A visual spherical cap over the writing area; with `contact`, a patch of it to touch.

  What the nib touches is a `contact_patch.ContactPatch`, kept tangent to
  the sphere under it (`follow`).

  The mesh is built for the nominal sphere; `place` moves it rigidly, and
  with a radius change rewrites its vertices for the re-curved sphere.
  """

  def _build(self, surface, bounds, thickness_m=0.004, contact=False, name="sphere_cap"):
    self._mjcf_root = mjcf.from_path(assets.xml_path("sphere_cap.xml"))
    self._mjcf_root.model = name
    self._material_bounds = self._sheet_bounds = tuple(bounds)
    self._thickness_m = thickness_m
    self._surface = surface
    vertices, faces = cap_mesh(surface, bounds, thickness_m)
    self._nominal_vertices = vertices
    self._mesh = self._mjcf_root.asset.add("mesh", name="cap", vertex=vertices.ravel(),
                                           face=faces.ravel())
    self._body = self._mjcf_root.find("body", "sphere_cap")
    self._geom = self._body.add(
        "geom", name="cap", type="mesh", mesh=self._mesh, material="surface")
    self._tile_grid = tile_grid(surface, bounds, thickness_m)
    self._tile_meshes, self._tile_geoms = [], []
    for k, corners in enumerate(cap_tiles(surface, bounds, thickness_m, self._tile_grid)):
      self._tile_meshes.append(self._mjcf_root.asset.add("mesh", name=f"solid_{k}",
                                                         vertex=corners.ravel()))
      self._tile_geoms.append(self._body.add("geom", name=f"solid_{k}", type="mesh", group=3,
                                             mesh=self._tile_meshes[-1], rgba=(0, 0, 0, 0)))
    self._solids = {"the ball" if surface.convex else "the bowl": self._tile_geoms}
    self._patch = contact_patch.ContactPatch(
        "sphere_cap_patch", 1.0 / surface.radius_m) if contact else None

  def place(self, physics, offset, pivot_xy):
    """Moves the cap by `offset` (an `offset.SurfaceOffset`), re-curving its mesh for `dr_m`.

    A radius change about the point under the pivot moves the rest of the
    cap by the difference of the sags r^2 / 2R: 2.1-2.2 mm at the writing
    area's corners (0.56 m from the axis) for |dr| = 20 mm at R = 1.3 m,
    6-7 mm at R = 0.85 m, where a picture shows 0.9 mm a pixel. So the
    vertices are rewritten in the compiled model (`mesh_vert`, and the GL
    copy if the physics renders already). The normals are kept: they turn
    by under 1 degree for the jitter's 20 mm (2.5 degrees at most, 50 mm on
    the smallest sphere), which no shading shows. The mesh is only seen:
    the nib touches the patch, which follows the moved sphere itself.
    """
    super().place(physics, offset, pivot_xy)
    top = offset.recurved(self._surface, pivot_xy) if offset.dr_m else self._surface
    # With no radius change too: a physics may still hold an earlier episode's re-curved cap.
    _write_vertices(physics, self._tile_meshes, self._tile_geoms,
                    cap_tiles(top, self._material_bounds, self._thickness_m, self._tile_grid))
    if offset.dr_m:
      vertices = cap_mesh(top, self._material_bounds, self._thickness_m)[0]
    else:
      vertices = self._nominal_vertices
    if not _write_vertices(physics, [self._mesh], [self._geom], vertices[None]):
      return
    # Not `physics.contexts`: that would make a GL context for a physics that never renders.
    contexts = dm_control_compat.rendering_contexts_if_made(physics)
    if contexts:
      with contexts.gl.make_current() as ctx:
        ctx.call(mujoco.mjr_uploadMesh, physics.model.ptr, contexts.mujoco.ptr,
                 int(physics.bind(self._mesh).element_id))


def _write_vertices(physics, meshes, geoms, vertices):
  """Writes (N, V, 3) vertices of N meshes, in their body's frame, over the compiled meshes'.

  The tiles' hulls are their eight corners: MuJoCo's collision takes so few
  vertices one by one, not by its hull's graph, which the new ones may not fit.

  Returns:
    False if the meshes held these vertices already.
  """
  meshes, geoms = physics.bind(meshes), physics.bind(geoms)
  # MuJoCo keeps a mesh's vertices about its centroid, on its principal axes; the geom's
  # pose in the body is that frame.
  rotations = np.empty((len(vertices), 9))
  for rotation, quat in zip(rotations, geoms.quat):
    mujoco.mju_quat2Mat(rotation, quat)
  in_mesh = np.einsum("nvc,ncd->nvd", vertices - geoms.pos[:, None], rotations.reshape(-1, 3, 3))
  index = meshes.vertadr[:, None] + np.arange(vertices.shape[1])
  model = physics.model
  if np.allclose(model.mesh_vert[index], in_mesh, rtol=0.0, atol=1e-6):  # float32 holds 0.03 um
    return False
  model.mesh_vert[index] = in_mesh
  # The broad phase's bounds in the geom's frame, as the compiler sets them: the vertices' box.
  low, high = in_mesh.min(axis=1), in_mesh.max(axis=1)
  model.geom_aabb[geoms.element_id] = np.concatenate([(low + high) / 2, (high - low) / 2], axis=1)
  model.geom_rbound[geoms.element_id] = np.linalg.norm(np.abs(low + high) / 2 + (high - low) / 2,
                                                       axis=1)
  return True
