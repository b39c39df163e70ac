"""A sphere written on from above: the course brief's orthographic projection."""

import dataclasses
import math

import numpy as np


@dataclasses.dataclass(frozen=True)
class Sphere:
  """A sphere written on from above: the inside of a bowl, or a ball's top.

  Attributes:
    centre: (x, y, z) of the sphere's centre, metres.
    radius_m: its radius.
    convex: False writes on the inside (concave, the brief's
      z = C_z - sqrt(R^2 - r^2)); True on the outside, z = C_z + sqrt(...).
  """
  centre: tuple
  radius_m: float = 1.3
  convex: bool = False

  def __post_init__(self):
    if not self.radius_m > 0:
      raise ValueError(f"radius must be positive, got {self.radius_m}")

  @classmethod
  def through(cls, point, radius_m=1.3, convex=False):
    """The sphere whose vertical axis passes through `point` = (x, y, z),
    with the written side of the surface at that point."""
    x, y, z = point
    return cls(centre=(x, y, z - radius_m if convex else z + radius_m),
               radius_m=radius_m, convex=convex)

  @property
  def _side(self):
    return 1.0 if self.convex else -1.0

  def project(self, xy):
    """(N, 3) points of the surface under the (N, 2) layout points `xy`.

    Raises:
      ValueError: if a point lies farther than the radius from the axis.
    """
    xy = np.atleast_2d(np.asarray(xy, dtype=float))
    c = np.asarray(self.centre, dtype=float)
    r_squared = ((xy - c[:2])**2).sum(axis=1)
    if np.any(r_squared > self.radius_m**2):
      raise ValueError(f"points up to {np.sqrt(r_squared.max()):.3f} m from the sphere's axis "
                       f"cannot be projected on a sphere of radius {self.radius_m} m")
    z = c[2] + self._side * np.sqrt(self.radius_m**2 - r_squared)
    return np.column_stack([xy, z])

  def project_point(self, x_m, y_m):
    """(3,) the point of the sphere under one layout point: `project` for the per-step case.

    Raises:
      ValueError: if the point lies farther than the radius from the axis.
    """
    cx, cy, cz = self.centre
    r_squared = (x_m - cx)**2 + (y_m - cy)**2
    if r_squared > self.radius_m**2:
      raise ValueError(f"a point {math.sqrt(r_squared):.3f} m from the sphere's axis cannot be "
                       f"projected on a sphere of radius {self.radius_m} m")
    return np.array((x_m, y_m, cz + self._side * math.sqrt(self.radius_m**2 - r_squared)))

  def normal(self, points):
    """(N, 3) unit normals at the points, pointing to the pen's side."""
    offset = np.atleast_2d(points) - np.asarray(self.centre, dtype=float)
    return self._side * offset / np.linalg.norm(offset, axis=1, keepdims=True)

  def normal_at(self, point):
    """(3,) the unit normal at one (3,) point: `normal` for the per-step case."""
    (x, y, z), (cx, cy, cz) = point.tolist(), self.centre
    scale = self._side / math.sqrt((x - cx)**2 + (y - cy)**2 + (z - cz)**2)
    return np.array([(x - cx) * scale, (y - cy) * scale, (z - cz) * scale])

  def signed_distance(self, points):
    """(N,) metres from the surface of (N, 3) points, positive on the pen's side;
    a float for one (3,) point."""
    points = np.asarray(points)
    if points.ndim == 1:  # the per-step case: plain floats are faster
      (x, y, z), (cx, cy, cz) = points.tolist(), self.centre
      return self._side * (math.sqrt((x - cx)**2 + (y - cy)**2 + (z - cz)**2) - self.radius_m)
    distance = np.sqrt(np.square(points - np.asarray(self.centre, dtype=float)).sum(axis=1))
    return self._side * (distance - self.radius_m)
