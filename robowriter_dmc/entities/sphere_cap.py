"""The written part of a sphere: a thin spherical cap, generated as a mesh.

A sphere of 1.3 m radius would swallow the robot, so the scene shows only the
cap over the writing area, a shell `thickness_m` thick on the far side of the
written face.
"""

from dm_control import mjcf
import numpy as np

from robowriter_dmc import assets
from robowriter_dmc.entities import pen
from robowriter_dmc.entities import surface_prop

# Vertices along x and y: at 1.3 m radius a 25 mm grid sags 60 um between
# vertices, far below what a picture shows.
_GRID = (41, 25)
# Half the side of the tangent patch the nib touches, m, and where it waits.
_PATCH_HALF_M = 0.01
_PARKED = np.array([0.0, 0.0, -10.0])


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


class SphereCap(surface_prop.SurfaceProp):
  """A visual spherical cap over the writing area; with `contact`, a patch of it to touch.

  A heightfield's triangles make the nib's contact hop between them (one
  contact, then two), and the nib chatters (docs/contact.md has the
  figures). What the nib touches instead is a small box kept tangent to the
  sphere under it (`follow`), moved each step as a mocap body: the sphere's
  exact height and normal where the nib is, and one smooth contact.
  """

  def _build(self, surface, bounds, thickness_m=0.004, contact=False, name="sphere_cap"):
    self._mjcf_root = mjcf.from_path(assets.xml_path("sphere_cap.xml"))
    self._mjcf_root.model = name
    self._material_bounds, self._thickness_m = tuple(bounds), thickness_m
    vertices, faces = cap_mesh(surface, bounds, thickness_m)
    mesh = self._mjcf_root.asset.add("mesh", name="cap", vertex=vertices.ravel(),
                                     face=faces.ravel())
    self._body = self._mjcf_root.find("body", "sphere_cap")
    self._body.add(
        "geom", name="cap", type="mesh", mesh=mesh, material="surface")
    self._contact, self._patch_body = contact, None

  def attach_to(self, arena):
    """Attaches the cap to `arena`, and with `contact` its patch straight under the world.

    Mocap bodies must be children of the world body, and an entity's bodies
    hang from its attachment frame: the patch goes into the arena's own model.
    """
    arena.attach(self)
    if self._contact:
      body = arena.mjcf_model.worldbody.add("body", name="sphere_cap_patch", mocap=True)
      body.add("geom", name="sphere_cap_patch", type="box", size=(_PATCH_HALF_M,) * 3,
               pos=(0, 0, -_PATCH_HALF_M), contype=0, conaffinity=pen.NIB_CONTYPE,
               solref=pen.CONTACT_SOLREF, solimp=pen.CONTACT_SOLIMP, condim=pen.CONTACT_CONDIM,
               group=3, rgba=(0, 0, 0, 0))
      self._patch_body = body

  def follow(self, physics, surface, point, on_cap=True):
    """Puts the contact patch tangent to `surface` (where the sphere lies) under `point`.

    Away from the cap (`on_cap` False) or far above or below the surface, the
    patch is parked out of reach: there is no sphere to touch there.
    """
    if self._patch_body is None:
      return
    bound = physics.bind(self._patch_body)
    distance = float(surface.signed_distance(np.asarray(point)))
    if not on_cap or not -_PATCH_HALF_M < distance < _PATCH_HALF_M:
      bound.mocap_pos = _PARKED
      return
    top = surface.project(np.asarray(point[:2])[None])[0]
    bound.mocap_pos = top
    bound.mocap_quat = _quat_from_z(surface.normal(top)[0])


def _quat_from_z(z):
  """(w, x, y, z) of the shortest rotation taking +z to the unit vector `z`."""
  w = 1.0 + z[2]
  quat = np.array([w, -z[1], z[0], 0.0])
  return quat / np.linalg.norm(quat)
