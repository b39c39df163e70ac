"""A surface that is not where the plan thinks: its offset, and the jitter that draws one.

The planner writes on the nominal surface; the sheet or the sphere in the
scene may lie moved by an offset: on the sphere first a radius change dr
about its point under the writing area's centre (the pivot), which stays
put while the sphere gets flatter or deeper there; then a yaw about the
vertical axis through the pivot, and a shift (dx, dy, dz). Both surfaces
keep their kind (a plane stays horizontal, a sphere turns about a vertical
axis), so the moved surface is a `Plane` or a `Sphere` again. A point that
belongs on the nominal surface belongs at its image under `carry` on the
moved one: the rigid motion (`apply`), and with dr the height it has
gained on the re-curved sphere.
"""

import dataclasses
import math

import numpy as np

from robowriter_dmc.planning import surfaces

# surface_jitter's bounds (dx, dy, dz, yaw, dr) in m, m, m, rad, m: the plane's (a plane has
# no radius), and the sphere's centre and radius.
PLANE_JITTER = (0.02, 0.02, 0.01, math.radians(5.0), 0.0)
SPHERE_JITTER = (0.02, 0.02, 0.01, 0.0, 0.02)
# A bottle's: its label is a few centimetres across, and it keeps its axis (no yaw). A mesh's
# too: the text may fill a vase's band as a bottle's label.
CYLINDER_JITTER = MESH_JITTER = (0.005, 0.002, 0.002, 0.0, 0.0)
# surface_offset's bounds, (bound, unit) for dx, dy, dz, yaw and dr: beyond them the text leaves
# the sheet or the arm's reach. For dr: the point under the area's centre stays put; at the
# smallest radius, 0.85 m, 0.80 m still spans the sheet (0.59 m from the axis to its corners),
# and the bowl's height at the area's corners changes by 15-18 mm (5-6 mm at 1.3 m): within the
# pen's 50 mm lift and dz's own bound, so the text still lies on the sphere and within reach.
OFFSET_BOUNDS = ((0.1, "m"), (0.1, "m"), (0.05, "m"), (0.5, "rad"), (0.05, "m"))


@dataclasses.dataclass(frozen=True)
class SurfaceOffset:
  """Where the surface lies relative to the plan's: re-curved, then a yaw about the pivot, a shift.

  Attributes:
    dx_m, dy_m, dz_m: the shift, metres.
    yaw_rad: the turn about the vertical axis through the pivot, radians
      (counter-clockwise seen from above).
    dr_m: the sphere's radius change, metres, about its point under the
      pivot (`recurved`); 0 for a plane, which has no radius.
  """
  dx_m: float = 0.0
  dy_m: float = 0.0
  dz_m: float = 0.0
  yaw_rad: float = 0.0
  dr_m: float = 0.0

  @classmethod
  def draw(cls, random_state, bounds):
    """An offset uniform within +-`bounds` = (dx, dy, dz, yaw, dr) (m, m, m, rad, m).

    A zero bound (the plane's radius, the sphere's yaw) takes nothing from
    `random_state`.
    """
    if len(bounds) != 5:
      raise ValueError(f"draw takes 5 bounds (dx, dy, dz, yaw, dr) in m, m, m, rad, m, "
                       f"got {bounds!r}")
    return cls(*(float(random_state.uniform(-b, b)) if b else 0.0 for b in bounds))

  def as_tuple(self):
    """(dx_m, dy_m, dz_m, yaw_rad, dr_m)."""
    return (self.dx_m, self.dy_m, self.dz_m, self.yaw_rad, self.dr_m)

  def __bool__(self):
    return any(self.as_tuple())

  @property
  def rotation(self):
    """(3, 3) the yaw as a rotation matrix."""
    c, s = math.cos(self.yaw_rad), math.sin(self.yaw_rad)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])

  @property
  def quat(self):
    """(4,) the yaw as a unit quaternion, MuJoCo's (w, x, y, z)."""
    return np.array([math.cos(self.yaw_rad / 2), 0.0, 0.0, math.sin(self.yaw_rad / 2)])

  def apply(self, points, pivot_xy):
    """(N, 3) (or (3,)) nominal points carried with the surface: R (p - pivot) + pivot + d."""
    points = np.asarray(points, dtype=float)
    pivot = np.array([pivot_xy[0], pivot_xy[1], 0.0])
    moved = (points - pivot) @ self.rotation.T + pivot + [self.dx_m, self.dy_m, self.dz_m]
    return moved

  def undo(self, points, pivot_xy):
    """The inverse of `apply`: points in the surface's own (nominal) frame."""
    points = np.asarray(points, dtype=float)
    pivot = np.array([pivot_xy[0], pivot_xy[1], 0.0])
    return (points - pivot - [self.dx_m, self.dy_m, self.dz_m]) @ self.rotation + pivot

  def recurved(self, surface, pivot_xy):
    """The sphere `surface` with its radius changed by `dr_m`, before the yaw and the shift.

    Its point p under the pivot stays put and the centre c moves along the
    radius through p: c' = p + (R + dr) (c - p) / R. The surface gets
    flatter (dr > 0) or deeper there, in its own (the plan's) frame.

    Args:
      surface: a `surfaces.Sphere`, or another surface (returned as it is).
      pivot_xy: (x, y) of the writing area's centre, m.

    Raises:
      ValueError: for a radius change but on a sphere, or one that leaves no
        positive radius.
    """
    if not isinstance(surface, surfaces.Sphere):
      if self.dr_m and isinstance(surface, surfaces.Plane):
        raise ValueError(f"a plane has no radius to change: its offset takes dr_m=0, "
                         f"got dr_m={self.dr_m}")
      if self.dr_m:
        kind = "cylinder" if isinstance(surface, surfaces.Cylinder) else "mesh"
        raise ValueError(f"only a sphere's radius changes: a {kind}'s offset takes dr_m=0, "
                         f"got dr_m={self.dr_m}")
      return surface
    if not self.dr_m:
      return surface
    radius = surface.radius_m
    under = surface.project(np.asarray(pivot_xy, dtype=float)[None, :2])[0]
    centre = under + (radius + self.dr_m) / radius * (np.asarray(surface.centre, float) - under)
    return dataclasses.replace(surface, centre=tuple(float(c) for c in centre),
                               radius_m=radius + self.dr_m)

  def moved(self, surface, pivot_xy):
    """The `surface` where it lies: a `Plane`, a `Sphere` or a `Cylinder` again, a mesh
    `surfaces.Shifted`.

    Raises:
      ValueError: for a radius change but on a sphere (see `recurved`), or a
        yaw of a cylinder or a mesh.
    """
    surface = self.recurved(surface, pivot_xy)
    if isinstance(surface, surfaces.Plane):
      return surfaces.Plane(surface.height_m + self.dz_m)
    if isinstance(surface, surfaces.Cylinder) and self.yaw_rad:
      raise ValueError(f"a cylinder keeps its axis along {surface.axis}: its offset takes "
                       f"yaw=0, got yaw={self.yaw_rad}")
    if not isinstance(surface, (surfaces.Sphere, surfaces.Cylinder)):  # a mesh
      if self.yaw_rad:
        raise ValueError(f"a mesh turns with mesh_yaw, not its offset: its offset takes yaw=0, "
                         f"got yaw={self.yaw_rad}")
      shift = (self.dx_m, self.dy_m, self.dz_m)
      return surfaces.Shifted(surface, shift) if any(shift) else surface
    centre = self.apply(np.asarray(surface.centre, dtype=float), pivot_xy)
    return dataclasses.replace(surface, centre=tuple(float(c) for c in centre))

  def carry(self, points, surface, pivot_xy):
    """(N, 3) points planned over the nominal `surface`, where they lie over the moved one.

    Each keeps its place (x, y) on the surface and its height above it,
    measured vertically: `apply`, and with a radius change the height the
    re-curved sphere gained there (2.1 mm at the writing area's corners,
    0.56 m from the axis, for dr = 20 mm at R = 1.3 m; rigidly carried, the
    points would miss it by that).

    Args:
      points: (N, 3) (or (3,)) points in the plan's frame, m.
      surface: the nominal `Surface` they were planned on.
      pivot_xy: (x, y) of the writing area's centre, m.
    """
    points = np.asarray(points, dtype=float)
    carried = self.apply(points, pivot_xy)
    if not self.dr_m:
      return carried
    xy = np.atleast_2d(points)[:, :2]
    gained = self.recurved(surface, pivot_xy).project(xy)[:, 2] - surface.project(xy)[:, 2]
    # The yaw and the shift keep the vertical: the gain adds to z where the points went.
    carried[..., 2] += gained.reshape(carried.shape[:-1])
    return carried
