"""A surface that is not where the plan thinks: its rigid offset, and the jitter that draws one.

The planner writes on the nominal surface; the sheet or the sphere in the
scene may lie moved by an offset: a yaw about the vertical axis through the
writing area's centre (the pivot), then a shift (dx, dy, dz). Both surfaces
keep their kind under that motion (a plane stays horizontal, a sphere
turns about a vertical axis), so the moved surface is a `Plane` or a
`Sphere` again, and a point that belongs on the nominal surface belongs at
its image under the motion on the moved one.
"""

import dataclasses
import math

import numpy as np

from robowriter_dmc import surfaces

# surface_jitter's bounds: the plane's (m, m, m, rad), and the sphere's centre.
PLANE_JITTER = (0.02, 0.02, 0.01, math.radians(5.0))
SPHERE_JITTER = (0.02, 0.02, 0.01, 0.0)


@dataclasses.dataclass(frozen=True)
class SurfaceOffset:
  """Where the surface lies relative to the plan's: yaw about the pivot, then a shift.

  Attributes:
    dx_m, dy_m, dz_m: the shift, metres.
    yaw_rad: the turn about the vertical axis through the pivot, radians
      (counter-clockwise seen from above).
  """
  dx_m: float = 0.0
  dy_m: float = 0.0
  dz_m: float = 0.0
  yaw_rad: float = 0.0

  @classmethod
  def draw(cls, random_state, bounds):
    """An offset uniform within +-`bounds` = (dx, dy, dz, yaw) (m, m, m, rad)."""
    return cls(*(float(random_state.uniform(-b, b)) if b else 0.0 for b in bounds))

  def as_tuple(self):
    """(dx_m, dy_m, dz_m, yaw_rad)."""
    return (self.dx_m, self.dy_m, self.dz_m, self.yaw_rad)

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

  def moved(self, surface, pivot_xy):
    """The `surface` where it lies: a `Plane` or a `Sphere` again."""
    if isinstance(surface, surfaces.Plane):
      return surfaces.Plane(surface.height_m + self.dz_m)
    centre = self.apply(np.asarray(surface.centre, dtype=float), pivot_xy)
    return dataclasses.replace(surface, centre=tuple(float(c) for c in centre))

