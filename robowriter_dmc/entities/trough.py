"""A trough lying on the desk: the inside of a cylinder (convex=False), written from above.

A half-pipe, a tube cut along its axis, open on top: the lower half of a
wall `WALL_M` thick round the cylinder, with a label inside its bottom where
the ink goes. The text is projected straight down onto the far wall (the
inside's root, as the sphere's bowl). The wall is only seen (MuJoCo would
collide it as its convex hull: the trough filled in); what the arm must not
run into is the wall rebuilt as convex tiles, one per sector round it, and
what a sprung nib touches is a `contact_patch.ContactPatch`, tangent under
the nib (inside a concave wall the patch lies behind the surface, in the
wall). The desk under it is the plane tasks' wood.

Inside, the vertical pen's barrel comes nearer the wall than the nib: where
the wall is steep the barrel, beside the nib and a centimetre up the pen,
would cut into it. The band written in is kept to where it clears
(`label_area`).
"""

import math

import numpy as np

from robowriter_dmc.entities import arena
from robowriter_dmc.entities import bottle
from robowriter_dmc.entities import contact_patch
from robowriter_dmc.entities import pen
from robowriter_dmc.entities import sphere_cap
from robowriter_dmc.entities import surface_prop
from robowriter_dmc.planning import layout as layout_lib
from robowriter_dmc.planning import surfaces
from robowriter_dmc.robots import ur5e

# The wall's thickness, m: it rests on the desk, its axis this much above the cylinder's radius.
WALL_M = 0.005
# The label's shell under the written face, m, as the bottle's.
_LABEL_THICKNESS_M = 0.001
# The trough reaches this far beyond its label at each end, m; the desk this far beyond it.
_END_M = 0.04
_DESK_BORDER_M = 0.1
_DESK_THICKNESS_M = 0.02
# Its wall round the half-pipe, in the seen mesh and in the solid tiles (7.5 degrees each: a
# tile's inner face is pushed out 0.09 mm on a 4 cm trough so that it clears the surface).
_SECTIONS = 96
_TILES = 24
# The label's mesh vertices along the axis and round it, as the bottle's.
_GRID_ALONG, _GRID_ROUND = 21, 24
_MARGIN_M = 0.004
# The vertical pen's barrel keeps at least this clear of the wall, m (the fault check lets
# geoms overlap by 1 mm: this keeps the barrel that much off it besides).
_BARREL_CLEARANCE_M = 0.001
# The close-up camera, from the arm's side, high enough to see over the near rim into the
# trough: behind and above its bottom, m.
_CLOSE_UP_FROM_M = (0.0, -0.12, 0.3)
_CLOSE_UP_FOVY_DEG = 45


def resting_on(desk_height_m, centre_xy, radius_m, axis, length_m, position=None,
               projection=None):
  """The `surfaces.Cylinder` (convex=False) of a trough lying on the desk along `axis`.

  Args:
    desk_height_m: the desk top's height, m.
    centre_xy: (x, y) under the label's middle, m.
    radius_m: the inside's radius, m.
    axis: "x" or "y": lying across the desk, or toward the arm.
    length_m: the label's length along the axis, m, or None (a bottle's, 20 cm).
    position: (x, y, z), m: where it stands instead, the middle of the bottom
      of its bounding box (under its axis).
    projection: the `surfaces.Projection` the text is projected along, or
      None: straight down.

  Raises:
    ValueError: for axis "z": the inside of a standing mug.
  """
  if axis == "z":
    raise ValueError("convex=False, the inside of a cylinder, is a trough lying on the desk "
                     "(axis 'x' or 'y'), written from above: a standing mug's inside (axis "
                     "'z') is out of reach of a pen held level")
  x, y = (float(c) for c in centre_xy)
  foot = np.array((x, y, desk_height_m) if position is None else position, dtype=float)
  return surfaces.Cylinder(centre=tuple(foot + (0.0, 0.0, radius_m + WALL_M)), axis=axis,
                           radius_m=radius_m, convex=False,
                           length_m=bottle.label_length_m(axis, length_m),
                           projection=projection or surfaces.DOWN)


def steepest_clear_deg(radius_m, max_deg=surfaces.MAX_STEEPNESS_DEG, step_deg=0.1):
  """The steepest point of the inside, degrees from its bottom, where a vertical pen's barrel
  clears the wall.

  With the nib at angle theta from the bottom, at (R sin theta, -R cos theta)
  from the axis, the barrel (radius r) ends h up the pen, where the wall is
  at sqrt(R^2 - (R cos theta - h)^2) across; above it the wall only leans
  away. The barrel clears it by `_BARREL_CLEARANCE_M` up to the returned
  angle (at most `max_deg`).
  """
  barrel_m, from_tip_m = pen.barrel_clearance()
  theta = np.radians(np.arange(0.0, max_deg + step_deg / 2, step_deg))
  height = from_tip_m - radius_m * np.cos(theta)  # the barrel's end, above the axis
  wall = np.sqrt(np.maximum(radius_m**2 - np.minimum(height, 0.0)**2, 0.0))
  clear = radius_m * np.sin(theta) + barrel_m + _BARREL_CLEARANCE_M <= wall
  if not clear[0]:
    raise ValueError(f"a trough of radius {radius_m} m is too narrow for the pen's barrel, "
                     f"{2 * barrel_m * 1e3:g} mm across: give it a larger radius")
  return float(np.degrees(theta[np.argmin(clear) - 1 if not clear.all() else -1]))


def label_area(surface, pen_mode):
  """The `layout.WritingArea` of the label inside: the band the pen can write in.

  A vertical pen writes where its barrel clears the wall
  (`steepest_clear_deg`), within the projection's steepness limit; a pen
  along the normal points at the axis, clear of the wall, and the arm
  follows it to `ur5e.MAX_PEN_TILT_DEG`.
  """
  steepest = (steepest_clear_deg(surface.radius_m) if pen_mode == "vertical" else
              min(surfaces.MAX_STEEPNESS_DEG, ur5e.MAX_PEN_TILT_DEG))
  band = bottle.writable_band(surface, steepest)
  if surface.projection.is_down:  # within the desk's writing area, seen from above
    band = layout_lib.WritingArea().clip(band)
  if band is None:
    raise ValueError(f"the trough lies outside {surface_prop.REACH_WORDS}")
  u_min, v_min, u_max, v_max = band
  return layout_lib.WritingArea(x_min_m=u_min, y_min_m=v_min, x_max_m=u_max, y_max_m=v_max,
                                margin_m=_MARGIN_M,
                                min_base_distance_m=layout_lib.WritingArea.min_base_distance_m
                                if surface.projection.is_down else 0.0)


# From a frame with the cylinder's axis along z and the trough's bottom along +y to the world's:
# its columns are where that frame's x, y and z point.
_TURNS = {"x": ((0.0, 0.0, 1.0), (-1.0, 0.0, 0.0), (0.0, -1.0, 0.0)),
          "y": ((1.0, 0.0, 0.0), (0.0, 0.0, 1.0), (0.0, -1.0, 0.0))}


def _to_world(surface):
  """The 4x4 transform from the trough's own frame (the axis along z through the centre, the
  bottom along +y) to the world's."""
  transform = np.eye(4)
  transform[:3, :3], transform[:3, 3] = _TURNS[surface.axis], surface.centre
  return transform


def wall_mesh(surface, half_length_m, inner_m):
  """The trough's wall as a closed `trimesh.Trimesh`: the lower half of a tube from `inner_m`
  to the radius plus `WALL_M` round the axis, `half_length_m` either side of the centre."""
  import trimesh  # here, not with the package: only a trough needs it (0.8 s to import)
  outer = surface.radius_m + WALL_M
  profile = [(inner_m, -half_length_m), (outer, -half_length_m), (outer, half_length_m),
             (inner_m, half_length_m), (inner_m, -half_length_m)]
  # Round +y, from +x to -x: its bottom along +y, the rim at +x and -x.
  wall = trimesh.creation.revolve(profile, angle=math.pi, sections=_SECTIONS)
  rims = []
  for side in (1.0, -1.0):  # the cut faces along the rim: revolve would need a triangulator
    corners = np.array([(side * r, 0.0, z) for r, z in profile[:4]])
    rims.append(trimesh.Trimesh(corners, [(0, 1, 2), (0, 2, 3)]))
  closed = trimesh.util.concatenate([wall, *rims])
  closed.merge_vertices()
  trimesh.repair.fix_normals(closed)
  closed.apply_transform(_to_world(surface))
  return closed


def wall_tiles(surface, half_length_m, tiles=_TILES):
  """(T, 8, 3) corners of convex tiles that make the wall, each one sector round it.

  A tile's inner face is flat: its inner corners lie 1/cos(half the sector)
  out from the radius, so the face's middle, nearest the axis, is on the
  surface and the tile stays within the wall.
  """
  import trimesh  # as in `wall_mesh`
  edges = np.linspace(-math.pi / 2, math.pi / 2, tiles + 1)  # from the bottom, round the axis
  inner = surface.radius_m / math.cos((edges[1] - edges[0]) / 2)
  outer = surface.radius_m + WALL_M
  corners = [[(radius * math.sin(angle), radius * math.cos(angle), end)
              for angle in (low, high) for radius in (inner, outer)
              for end in (-half_length_m, half_length_m)]
             for low, high in zip(edges[:-1], edges[1:])]
  return trimesh.transform_points(np.reshape(corners, (-1, 3)),
                                  _to_world(surface)).reshape(tiles, 8, 3)


class Trough(surface_prop.SurfaceProp):
  """A trough of the cylinder's radius lying on a desk, with a label inside where the ink goes.

  Its camera "trough/close_up" looks into it from the arm's side.

  Args:
    surface: the `surfaces.Cylinder` of its inside (convex=False).
    label_bounds: (x_min, y_min, x_max, y_max) of the label seen from above, m.
    desk_height_m: the desk top's height, m.
    contact: a sprung nib touches it (a tangent patch under the nib).
  """

  def _build(self, surface, label_bounds, desk_height_m, contact=False, name="trough"):
    self._load_labelled("trough", name, surface, label_bounds)
    half_length = surface.length_m / 2 + _END_M
    # Seen a label's thickness behind the written face: the label's face shows whole.
    wall = wall_mesh(surface, half_length, surface.radius_m + _LABEL_THICKNESS_M)
    shape = self._mjcf_root.asset.add("mesh", name="wall", vertex=wall.vertices.ravel(),
                                      face=wall.faces.ravel(), inertia="shell")
    self._body.add("geom", name="wall", type="mesh", mesh=shape, material="glaze")
    grid = (_GRID_ALONG, _GRID_ROUND) if surface.axis == "x" else (_GRID_ROUND, _GRID_ALONG)
    vertices, faces = sphere_cap.cap_mesh(surface, label_bounds, _LABEL_THICKNESS_M, grid=grid)
    label = self._mjcf_root.asset.add("mesh", name="label", vertex=vertices.ravel(),
                                      face=faces.ravel())
    self._body.add("geom", name="label", type="mesh", mesh=label, material="label")
    tiles = []
    for k, corners in enumerate(wall_tiles(surface, half_length)):
      tile = self._mjcf_root.asset.add("mesh", name=f"solid_{k}", vertex=corners.ravel())
      tiles.append(self._body.add("geom", name=f"solid_{k}", type="mesh", mesh=tile, group=3,
                                  rgba=(0, 0, 0, 0)))
    centre = np.asarray(surface.centre)
    reach = np.full(2, surface.radius_m + WALL_M + _DESK_BORDER_M)
    reach["xy".index(surface.axis)] = half_length + _DESK_BORDER_M
    self._desk = self._body.add(
        "geom", name="desk", type="box", material="wood",
        pos=(centre[0], centre[1], desk_height_m - _DESK_THICKNESS_M / 2),
        size=(reach[0], reach[1], _DESK_THICKNESS_M / 2))
    self._solids = {"the trough": tiles, "the desk": [self._desk]}
    self._patch = contact_patch.ContactPatch(
        f"{name}_patch", surface.max_curvature_per_m) if contact else None
    at = centre - (0.0, 0.0, surface.radius_m)
    eye = at + np.asarray(_CLOSE_UP_FROM_M) * max(1.0, surface.length_m / 0.2)
    self._mjcf_root.worldbody.add("camera", name="close_up", pos=eye,
                                  xyaxes=arena.camera_axes(eye, at), fovy=_CLOSE_UP_FOVY_DEG)

  @property
  def surface(self):
    """The `surfaces.Cylinder` the trough was built for."""
    return self._surface
