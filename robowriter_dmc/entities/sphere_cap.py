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
# The contact heightfield's spacing: a chord of h sags h^2 / 8R, 2.4 um at 5 mm.
_HFIELD_STEP_M = 0.005
_HFIELD_BASE_M = 0.004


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


def cap_heights(surface, bounds, step_m=None):
  """The surface's heights on a grid over `bounds`, as a heightfield takes them.

  Returns:
    heights: (rows, cols) z of the surface, m; rows run along y, columns along x.
    size: (x half-width, y half-width) of the grid, m.
  """
  step_m = step_m or _HFIELD_STEP_M
  x_min, y_min, x_max, y_max = bounds
  cols = int(np.ceil((x_max - x_min) / step_m)) + 1
  rows = int(np.ceil((y_max - y_min) / step_m)) + 1
  x, y = np.meshgrid(np.linspace(x_min, x_max, cols), np.linspace(y_min, y_max, rows))
  heights = surface.project(np.column_stack([x.ravel(), y.ravel()]))[:, 2].reshape(rows, cols)
  return heights, ((x_max - x_min) / 2, (y_max - y_min) / 2)


class SphereCap(surface_prop.SurfaceProp):
  """A visual spherical cap over the writing area; with `contact`, a heightfield to touch.

  The heightfield (`cap_heights`) has the sphere's heights every 5 mm and
  collides with a sprung nib only (`pen.NIB_CONTYPE`); it is not drawn.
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
    if contact:
      heights, (half_x, half_y) = cap_heights(surface, bounds)
      low, rise = heights.min(), max(heights.max() - heights.min(), 1e-6)
      hfield = self._mjcf_root.asset.add(
          "hfield", name="cap_contact", nrow=heights.shape[0], ncol=heights.shape[1],
          size=(half_x, half_y, rise, _HFIELD_BASE_M), elevation=((heights - low) / rise).ravel())
      self._body.add("geom", name="cap_contact", type="hfield", hfield=hfield,
                     pos=((bounds[0] + bounds[2]) / 2, (bounds[1] + bounds[3]) / 2, low),
                     contype=0, conaffinity=pen.NIB_CONTYPE, solref=pen.CONTACT_SOLREF,
                     solimp=pen.CONTACT_SOLIMP, condim=pen.CONTACT_CONDIM, group=3, rgba=(0, 0, 0, 0))
