"""A bottle lying on the desk, or a mug standing on it: its label the written part of a cylinder.

The bottle is a MuJoCo cylinder, solid and smooth (it is what the arm must
not run into, and what a sprung nib touches); the label wrapped round it is
a thin shell generated as a mesh over the label's layout area
(`sphere_cap.cap_mesh` serves any surface with `project` and `normal`), only
seen. A lying bottle is written from above; a standing mug level from the
arm, along +y. The desk under it is the plane tasks' wood.
"""

import math

import numpy as np

from robowriter_dmc.entities import arena
from robowriter_dmc.entities import pen
from robowriter_dmc.entities import sphere_cap
from robowriter_dmc.entities import surface_prop
from robowriter_dmc.planning import layout as layout_lib
from robowriter_dmc.planning import surfaces
from robowriter_dmc.robots import ur5e

# The label's shell, under the written face, m: thin enough that the bottle's
# side stays within it, and the label shows as a sheet round it.
_LABEL_THICKNESS_M = 0.001
# The bottle reaches this far beyond its label at each end, m; the desk this far
# beyond the bottle on every side.
_BOTTLE_END_M = 0.04
_DESK_BORDER_M = 0.1
_DESK_THICKNESS_M = 0.02
# Vertices of the label's mesh along the axis and round it: at 4 cm radius a
# 60-degree band in 24 steps sags 24 um between vertices, far below a pixel.
_GRID_ALONG, _GRID_ROUND = 21, 24
# The label's writing area keeps this clear of its edges (a sheet's 2 cm would
# leave a 4 cm bottle a 3 cm band), m.
_MARGIN_M = 0.004
# A mug stands this much farther from the arm than a bottle lies (its pen, 12 cm long, points
# at it level from the arm's side), and its label starts this high above the desk: clear of
# the wrist, whose housing reaches 45 mm round the level pen's axis, m.
_MUG_BEYOND_M = 0.15
_MUG_FOOT_M = 0.05
# The labels' lengths by default, and the tallest a mug's may be, m: the arm leaves a taller
# mug's label sweeping the pen through its top.
_BOTTLE_LENGTH_M, _MUG_LENGTH_M, _MUG_MAX_LENGTH_M = 0.2, 0.1, 0.12
# A mug's side is written level, from the arm: along +y.
_FROM_THE_ARM = surfaces.Projection(direction=(0.0, 1.0, 0.0))
# The close-up camera, from the arm's side of the desk: behind and above the label, m, and its
# field of view, degrees, which frames the default 20 cm label.
_CLOSE_UP_FROM_M = (0.0, -0.28, 0.2)
_CLOSE_UP_FOVY_DEG = 45


def label_length_m(axis, length_m=None):
  """The label's length along the axis, m: `length_m`, or a bottle's 20 cm, a mug's 10 cm.

  Raises:
    ValueError: for a mug taller than `_MUG_MAX_LENGTH_M`.
  """
  if axis == "z" and length_m is not None and length_m > _MUG_MAX_LENGTH_M:
    raise ValueError(f"length={length_m} m: a standing mug's label is at most "
                     f"{_MUG_MAX_LENGTH_M} m tall; above that the mug's top is in the way of the "
                     f"pen as the arm leaves it (a 20 cm one is hit on the way back)")
  if length_m is not None:
    return length_m
  return _MUG_LENGTH_M if axis == "z" else _BOTTLE_LENGTH_M


def resting_on(desk_height_m, centre_xy, radius_m, axis, length_m, position=None,
               projection=None):
  """The `surfaces.Cylinder` of a bottle lying on the desk, or a mug standing on it.

  A bottle (axis "x" or "y") lies with its middle over `centre_xy` and is
  written from above. A mug (axis "z") stands `_MUG_BEYOND_M` farther from
  the arm than `centre_xy`, its side written along +y, from the arm: its
  label's lower edge `_MUG_FOOT_M` above the desk.

  Args:
    desk_height_m: the desk top's height, m.
    centre_xy: (x, y) under the label's middle, m.
    radius_m: the cylinder's radius, m.
    axis: "x" or "y": lying across the desk, or toward the arm; "z": standing.
    length_m: the label's length along the axis, m, or None (`label_length_m`).
    position: (x, y, z), m: where it stands instead, the middle of the bottom
      of its bounding box (under its axis, lying; its foot's centre, standing).
    projection: the `surfaces.Projection` the text is projected along, or
      None: straight down onto a bottle, level from the arm onto a mug.

  Raises:
    ValueError: for a projection along the axis (it never meets the side).
  """
  x, y = (float(c) for c in centre_xy)
  length_m = label_length_m(axis, length_m)
  if axis == "z":
    foot = np.array((x, y + _MUG_BEYOND_M, desk_height_m) if position is None else position)
    return surfaces.Cylinder(
        centre=tuple(foot + (0.0, 0.0, _MUG_FOOT_M + length_m / 2)), axis="z",
        radius_m=radius_m, convex=True, length_m=length_m,
        projection=projection or _FROM_THE_ARM)
  foot = np.array((x, y, desk_height_m) if position is None else position)
  return surfaces.Cylinder(centre=tuple(foot + (0.0, 0.0, radius_m)), axis=axis,
                           radius_m=radius_m, convex=True, length_m=length_m,
                           projection=projection or surfaces.DOWN)


def label_area(surface, pen_mode):
  """The `layout.WritingArea` of the label: the band the pen can write in.

  A vertical pen writes where the side faces up within the projection's
  steepness limit (`surfaces.MAX_STEEPNESS_DEG`); a pen along the normal
  leans with the side, and the arm follows it to `ur5e.MAX_PEN_TILT_DEG`.
  """
  steepest = (surfaces.MAX_STEEPNESS_DEG if pen_mode == "vertical" else
              min(surfaces.MAX_STEEPNESS_DEG, ur5e.MAX_PEN_TILT_DEG))
  band = writable_band(surface, steepest)
  if surface.projection.is_down:  # written from above: within the desk's writing area
    band = layout_lib.WritingArea().clip(band)
    if band is None:
      raise ValueError(f"the bottle lies outside {surface_prop.REACH_WORDS}")
  u_min, v_min, u_max, v_max = band
  # A layout plane not seen from above (a mug's, upright) lies far from the base: no base
  # distance to keep there.
  base = layout_lib.WritingArea.min_base_distance_m if surface.projection.is_down else 0.0
  return layout_lib.WritingArea(x_min_m=u_min, y_min_m=v_min, x_max_m=u_max, y_max_m=v_max,
                                margin_m=_MARGIN_M, min_base_distance_m=base)


def writable_band(surface, steepest_deg):
  """(u_min, v_min, u_max, v_max), m: where the side faces the pen within `steepest_deg`.

  Raises:
    ValueError: for a projection that is not across the axis (the band would
      not be a rectangle on the layout plane).
  """
  try:
    return surface.writable_region(steepest_deg)
  except ValueError:
    across = {"x": "(0, 0.5, -1)", "y": "(0.5, 0, -1)", "z": "(0.3, 1, 0)"}[surface.axis]
    raise ValueError(f"project_along={tuple(round(c, 3) for c in surface.projection.direction)} "
                     f"must be across the cylinder's axis ({surface.axis}), at right angles "
                     f"to it, e.g. {across}") from None


def label_bounds(area):
  """(x_min, y_min, x_max, y_max) of the label that takes ink, m: the whole band the pen can
  write in (the area's margin keeps the text inside it)."""
  return area.x_min_m, area.y_min_m, area.x_max_m, area.y_max_m


def _quat_along(axis):
  """(w, x, y, z) turning a MuJoCo cylinder's own axis, z, onto world `axis`."""
  half = math.sqrt(0.5)
  return {"x": (half, 0.0, half, 0.0), "y": (half, -half, 0.0, 0.0),
          "z": (1.0, 0.0, 0.0, 0.0)}[axis]


class Bottle(surface_prop.SurfaceProp):
  """A bottle of the cylinder's radius lying on a desk, with a label where the ink goes.

  Its camera "bottle/close_up" frames the label from the arm's side.

  Args:
    surface: the `surfaces.Cylinder` of its outside.
    label_bounds: (x_min, y_min, x_max, y_max) of the label, m (the label
      wraps round the top, so these are its extent seen from above).
    desk_height_m: the desk top's height, m (the desk is drawn there, under
      the bottle).
    contact: the bottle collides with a sprung nib (`pen.NIB_CONTYPE`).
  """

  def _build(self, surface, label_bounds, desk_height_m, contact=False, name="bottle"):
    self._load_labelled("bottle", name, surface, label_bounds)
    centre = np.asarray(surface.centre)
    half_length = surface.length_m / 2 + _BOTTLE_END_M
    body_centre = centre.copy()
    if surface.axis == "z":  # a mug stands on its foot: from there to above its label
      foot, top = centre[2] - surface.length_m / 2 - _MUG_FOOT_M, centre[2] + half_length
      body_centre[2], half_length = (foot + top) / 2, (top - foot) / 2
    self._bottle = self._body.add(
        "geom", name="bottle", type="cylinder", material="glass", pos=body_centre,
        size=(surface.radius_m - _LABEL_THICKNESS_M, half_length),
        quat=_quat_along(surface.axis))
    if contact:  # what the nib touches: the side itself, under the label's visual shell
      self._body.add("geom", name="side", type="cylinder", pos=body_centre,
                     size=(surface.radius_m, half_length), quat=_quat_along(surface.axis),
                     group=3, rgba=(0, 0, 0, 0), contype=0, conaffinity=pen.NIB_CONTYPE,
                     solref=pen.CONTACT_SOLREF, solimp=pen.CONTACT_SOLIMP,
                     condim=pen.CONTACT_CONDIM)
    vertices, faces = sphere_cap.cap_mesh(surface, label_bounds, _LABEL_THICKNESS_M,
                                          grid=self._grid(surface.axis))
    mesh = self._mjcf_root.asset.add("mesh", name="label", vertex=vertices.ravel(),
                                     face=faces.ravel())
    self._body.add("geom", name="label", type="mesh", mesh=mesh, material="label")
    # The desk under it, its top where the bottle rests.
    reach = np.full(2, surface.radius_m + _DESK_BORDER_M)  # a mug's: round its foot
    if surface.axis != "z":
      reach["xy".index(surface.axis)] = half_length + _DESK_BORDER_M
    self._desk = self._body.add(
        "geom", name="desk", type="box", material="wood",
        pos=(centre[0], centre[1], desk_height_m - _DESK_THICKNESS_M / 2),
        size=(reach[0], reach[1], _DESK_THICKNESS_M / 2))
    self._solids = {"the bottle": [self._bottle], "the desk": [self._desk]}
    at = centre + ((0.0, -surface.radius_m, 0.0) if surface.axis == "z" else
                   (0.0, 0.0, surface.radius_m))
    eye = at + np.asarray(_CLOSE_UP_FROM_M) * max(1.0, surface.length_m / 0.2)
    self._mjcf_root.worldbody.add("camera", name="close_up", pos=eye,
                                  xyaxes=arena.camera_axes(eye, at), fovy=_CLOSE_UP_FOVY_DEG)

  @staticmethod
  def _grid(axis):
    """(vertices along the layout's u, along its v) of the label's mesh."""
    return (_GRID_ALONG, _GRID_ROUND) if axis == "x" else (_GRID_ROUND, _GRID_ALONG)

  @property
  def surface(self):
    """The `surfaces.Cylinder` the bottle was built for."""
    return self._surface
