"""Any triangle mesh on the desk: a vase, a car's door panel, a student's STL, with its label.

The mesh is only seen (MuJoCo would collide it as its convex hull: a vase's
neck filled out to its belly). What the arm must not run into is the part of
it the pen faces, rebuilt as convex tiles that lie within it; what a sprung
nib touches is a `contact_patch.ContactPatch` kept tangent to it under the
nib. The label, where the ink goes, is a thin shell over the writing area
(`sphere_cap.cap_mesh`, which serves any surface with `project` and
`normal`). The desk under it is the plane tasks' wood.
"""

import math

import numpy as np

from robowriter_dmc.entities import arena
from robowriter_dmc.entities import contact_patch
from robowriter_dmc.entities import sphere_cap
from robowriter_dmc.entities import surface_prop
from robowriter_dmc.planning import layout as layout_lib
from robowriter_dmc.planning import surfaces
from robowriter_dmc.robots import ur5e

# A mesh written level stands this much farther from the arm than the writing area's centre,
# and its label starts this high above the desk: a mug's place (`bottle`), clear of the wrist,
# whose housing reaches 45 mm round the level pen's axis, m.
_LEVEL_BEYOND_M, _LEVEL_FOOT_M = 0.15, 0.05
# The writable region is searched on a grid this fine, m (a smooth mesh's normals turn by
# under a degree over it), and the label keeps this clear of its edges, m.
_REGION_STEP_M = 0.002
_MARGIN_M = 0.004
# The label's shell under the written face, m, and its vertices along u and v: a 4 cm band
# sags 8 um between them on a 6 cm vase.
_LABEL_THICKNESS_M = 0.001
_LABEL_GRID = (41, 41)
# The solid tiles: one per layout cell of this side, m, a shell this thick under the face.
_TILE_M = 0.03
_TILE_THICKNESS_M = 0.005
_DESK_BORDER_M = 0.1
_DESK_THICKNESS_M = 0.02
# The close-up camera: back from the label along the approach, at least this far or this
# many times the label's longer side, m, and its field of view, degrees.
_CLOSE_UP_BACK_M, _CLOSE_UP_BACK_SIDES = 0.35, 1.5
_CLOSE_UP_FOVY_DEG = 45


def resting_on(mesh, desk_height_m, centre_xy, scale=1.0, yaw_rad=0.0, position=None,
               projection=surfaces.DOWN):
  """The `surfaces.MeshSurface` of `mesh` scaled, turned and stood on the desk.

  The mesh is scaled about its own origin, turned by `yaw_rad` about the
  vertical, then moved so that the bottom of its bounding box stands, at its
  middle, at `position`: by default on the desk under `centre_xy`, or
  `_LEVEL_BEYOND_M` beyond it when it is written level.

  Args:
    mesh: an STL, OBJ or PLY file's path, or a `trimesh.Trimesh`.
    desk_height_m: the desk top's height, m.
    centre_xy: (x, y) of the writing area's centre, m.
    scale: metres per unit of the mesh.
    yaw_rad: the turn about z, radians.
    position: (x, y, z), m, or None.
    projection: the `surfaces.Projection` the text is projected along.

  Raises:
    ValueError: naming the file and the problem, for a mesh that does not
      load or is not a usable surface (`surfaces.load_mesh`).
  """
  if isinstance(mesh, str):
    posed = surfaces.MeshSurface.from_file(mesh, yaw_rad=yaw_rad, scale=scale)
  else:
    posed = surfaces.MeshSurface.from_trimesh(mesh, yaw_rad=yaw_rad, scale=scale)
  if position is None:
    x, y = (float(c) for c in centre_xy)
    position = (x, y if projection.is_down else y + _LEVEL_BEYOND_M, desk_height_m)
  low, high = posed.mesh.bounds
  foot = np.array([(low[0] + high[0]) / 2, (low[1] + high[1]) / 2, low[2]])
  moved = posed.mesh.copy()
  moved.apply_translation(np.asarray(position, dtype=float) - foot)
  return surfaces.MeshSurface(moved, projection, posed.name)


def label_area(surface, pen_mode, desk_height_m):
  """The `layout.WritingArea` the text fits: the largest rectangle of the mesh the pen can write.

  A vertical pen writes where the mesh faces the pen within the projection's
  steepness limit (`surfaces.MAX_STEEPNESS_DEG`); a pen along the normal
  leans with it, and the arm follows it to `ur5e.MAX_PEN_TILT_DEG`. From
  above, the region is also kept within the desk's writing area, where the
  arm reaches; written level, `_LEVEL_FOOT_M` above the desk (`desk_height_m`, m).

  Raises:
    ValueError: naming the mesh, when no part of it faces the pen, or it
      bends there faster than the pen may turn
      (`surfaces.MAX_NORMAL_TURN_DEG_PER_MM`).
  """
  steepest = (surfaces.MAX_STEEPNESS_DEG if pen_mode == "vertical" else
              min(surfaces.MAX_STEEPNESS_DEG, ur5e.MAX_PEN_TILT_DEG))
  bounds = surface.footprint
  if surface.projection.is_down:
    bounds = layout_lib.WritingArea().clip(bounds)
    if bounds is None:
      raise ValueError(f"mesh {surface.name!r} lies outside {surface_prop.REACH_WORDS}")
  else:
    foot = surface.projection.to_layout([[0.0, 0.0, desk_height_m + _LEVEL_FOOT_M]])[0, 1]
    bounds = (bounds[0], max(bounds[1], foot), bounds[2], bounds[3])
  try:
    region = surfaces.writable_region(surface, bounds, _REGION_STEP_M, steepest)
  except ValueError:
    raise ValueError(f"mesh {surface.name!r} has no faces that the pen, approaching along "
                     f"{tuple(round(c, 3) for c in surface.projection.direction)}, meets "
                     f"within {steepest:g} degrees of facing it: turn it, or project_along "
                     f"another direction") from None
  turn = math.degrees(surface.max_curvature_per_m(region)) / 1000.0
  if turn > surfaces.MAX_NORMAL_TURN_DEG_PER_MM:
    raise ValueError(f"mesh {surface.name!r} bends by up to {turn:.1f} degrees per mm where "
                     f"the text would go, more than the "
                     f"{surfaces.MAX_NORMAL_TURN_DEG_PER_MM:g} the pen may turn (a radius under "
                     f"{180 / math.pi / surfaces.MAX_NORMAL_TURN_DEG_PER_MM:.0f} mm): smooth "
                     f"or scale it up")
  u_min, v_min, u_max, v_max = region
  return layout_lib.WritingArea(x_min_m=u_min, y_min_m=v_min, x_max_m=u_max, y_max_m=v_max,
                                margin_m=_MARGIN_M, min_base_distance_m=0.0)


def label_bounds(area):
  """(u_min, v_min, u_max, v_max) of the label that takes ink, m: the whole writable region."""
  return area.x_min_m, area.y_min_m, area.x_max_m, area.y_max_m


def solid_tiles(surface, thickness_m=_TILE_THICKNESS_M, tile_m=_TILE_M):
  """(T, 8, 3) corners of convex tiles within the mesh, under the part the pen faces.

  Each tile spans one cell of a `tile_m` grid over the mesh's footprint whose
  four corner rays meet it: those four points, pushed into the mesh along
  their normals by the cell's sag (so the tile's flat face clears a concave
  patch), and four more a `thickness_m` deeper.
  """
  u0, v0, u1, v1 = surface.footprint
  nu, nv = max(1, math.ceil((u1 - u0) / tile_m)), max(1, math.ceil((v1 - v0) / tile_m))
  u, v = np.meshgrid(np.linspace(u0, u1, nu + 1), np.linspace(v0, v1, nv + 1))
  points, normals = surface.cast(np.column_stack([u.ravel(), v.ravel()]))
  grid = np.concatenate([points, normals], axis=1).reshape(nv + 1, nu + 1, 6)
  cells = np.stack([grid[:-1, :-1], grid[:-1, 1:], grid[1:, 1:], grid[1:, :-1]], axis=2)
  cells = cells.reshape(-1, 4, 6)
  cells = cells[~np.isnan(cells).any(axis=(1, 2))]
  corners, normals = cells[..., :3], cells[..., 3:]
  diagonal = np.linalg.norm(corners[:, 2] - corners[:, 0], axis=1)
  sag = surfaces.chord_sag_m(diagonal, surface.max_curvature_per_m())[:, None, None]
  top = corners - sag * normals
  return np.concatenate([top, top - thickness_m * normals], axis=1)


class MeshProp(surface_prop.SurfaceProp):
  """A mesh standing on a desk, with a label where the ink goes.

  Its camera "mesh/close_up" frames the label from along the approach.

  Args:
    surface: the `surfaces.MeshSurface`, posed where it stands.
    label_bounds: (u_min, v_min, u_max, v_max) of the label on the layout
      plane, m.
    desk_height_m: the desk top's height, m.
    contact: a sprung nib touches it (a tangent patch under the nib).
  """

  def _build(self, surface, label_bounds, desk_height_m, contact=False, name="mesh"):
    self._load_labelled("mesh", name, surface, label_bounds)
    mesh = surface.mesh
    # Seen a label's thickness inside the written face, as the bottle is: the label's face,
    # on the surface itself, then shows whole instead of flickering through the mesh's.
    inside = mesh.vertices - _LABEL_THICKNESS_M * mesh.vertex_normals
    shape = self._mjcf_root.asset.add("mesh", name="shape", vertex=inside.ravel(),
                                      face=mesh.faces.ravel(), inertia="shell")
    self._shape = self._body.add("geom", name="shape", type="mesh", mesh=shape,
                                 material="ceramic")
    vertices, faces = sphere_cap.cap_mesh(surface, label_bounds, _LABEL_THICKNESS_M,
                                          grid=_LABEL_GRID)
    label = self._mjcf_root.asset.add("mesh", name="label", vertex=vertices.ravel(),
                                      face=faces.ravel())
    self._body.add("geom", name="label", type="mesh", mesh=label, material="label")
    tiles = []
    for k, corners in enumerate(solid_tiles(surface)):
      tile = self._mjcf_root.asset.add("mesh", name=f"solid_{k}", vertex=corners.ravel())
      tiles.append(self._body.add("geom", name=f"solid_{k}", type="mesh", mesh=tile, group=3,
                                  rgba=(0, 0, 0, 0)))
    low, high = mesh.bounds
    reach = (high[:2] - low[:2]) / 2 + _DESK_BORDER_M
    middle = (low[:2] + high[:2]) / 2
    self._desk = self._body.add(
        "geom", name="desk", type="box", material="wood",
        pos=(middle[0], middle[1], desk_height_m - _DESK_THICKNESS_M / 2),
        size=(reach[0], reach[1], _DESK_THICKNESS_M / 2))
    self._solids = {f"the mesh {surface.name!r}": tiles, "the desk": [self._desk]}
    self._patch = contact_patch.ContactPatch(
        f"{name}_patch", max(surface.max_curvature_per_m(label_bounds), 1e-3)) if contact else None
    centre_uv = ((label_bounds[0] + label_bounds[2]) / 2, (label_bounds[1] + label_bounds[3]) / 2)
    at = surface.project(np.array([centre_uv]))[0]
    side = max(label_bounds[2] - label_bounds[0], label_bounds[3] - label_bounds[1])
    back = max(_CLOSE_UP_BACK_M, _CLOSE_UP_BACK_SIDES * side)
    eye = at - back * surface.projection.d + (0.0, -0.1, 0.0)  # a little from the arm's side
    self._mjcf_root.worldbody.add("camera", name="close_up", pos=eye,
                                  xyaxes=arena.camera_axes(eye, at), fovy=_CLOSE_UP_FOVY_DEG)

  @property
  def surface(self):
    """The `surfaces.MeshSurface` the prop was built for."""
    return self._surface
