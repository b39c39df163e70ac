"""The horizontal plane: the sheet, written on from above."""

import dataclasses

import numpy as np

_UP = np.array([0.0, 0.0, 1.0])
_UP.flags.writeable = False


@dataclasses.dataclass(frozen=True)
class Plane:
  """The horizontal plane z = `height_m`, written on from above."""
  height_m: float = 0.10

  def project(self, xy):
    """(N, 3) points of the plane under the (N, 2) layout points `xy`."""
    xy = np.atleast_2d(np.asarray(xy, dtype=float))
    return np.column_stack([xy, np.full(len(xy), self.height_m)])

  def project_point(self, x_m, y_m):
    """(3,) the point of the plane under one layout point: `project` for the per-step case."""
    return np.array((x_m, y_m, self.height_m))

  def normal(self, points):
    """(N, 3) unit normals at the points, pointing to the pen's side."""
    return np.tile([0.0, 0.0, 1.0], (len(np.atleast_2d(points)), 1))

  def normal_at(self, point):
    """(3,) the unit normal at one (3,) point: `normal` for the per-step case."""
    del point
    return _UP

  def signed_distance(self, points):
    """(N,) metres above the surface (negative below it) of (N, 3) points;
    a float for one (3,) point."""
    points = np.asarray(points)
    if points.ndim == 1:
      return float(points[2]) - self.height_m
    return points[:, 2] - self.height_m
