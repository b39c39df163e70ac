"""A surface moved by a shift: a mesh where it lies this episode, its queries reused.

A `MeshSurface` holds what is costly to build (the ray index, the smoothed
normals, the per-step field), so a jittered mesh is not a new mesh each
episode: it is the same one asked in its own frame. A world point p of the
moved surface is p - s on the built one, and a layout point (u, v) is
(u, v) - (s_u, s_v), the shift's part across the rays.
"""

import dataclasses
import functools

import numpy as np


@dataclasses.dataclass(frozen=True, eq=False)
class Shifted:
  """`surface` moved by `shift_m` = (dx, dy, dz), m, along the same projection.

  It answers what the task asks of a surface (`project`, `project_point`,
  `normal`, `normal_at`, `signed_distance`, `cast`, `steepness_rad`) as the
  moved surface would.
  """
  surface: object
  shift_m: tuple

  def __post_init__(self):
    object.__setattr__(self, "shift_m", tuple(float(s) for s in self.shift_m))

  @functools.cached_property
  def _shift(self):
    return np.array(self.shift_m)

  @functools.cached_property
  def _shift_uv(self):
    return self.projection.axes[:2] @ self._shift

  @property
  def projection(self):
    return self.surface.projection

  @property
  def name(self):
    return self.surface.name

  def project(self, uv):
    """(N, 3) points of the moved surface on the rays of (N, 2) layout points."""
    return self.surface.project(np.atleast_2d(uv) - self._shift_uv) + self._shift

  def project_point(self, u_m, v_m):
    """(3,) the point on one layout point's ray."""
    du, dv = self._shift_uv
    return self.surface.project_point(u_m - du, v_m - dv) + self._shift

  def cast(self, uv):
    """(N, 3) points and (N, 3) normals on the rays of (N, 2) layout points; NaN on a miss."""
    points, normals = self.surface.cast(np.atleast_2d(uv) - self._shift_uv)
    return points + self._shift, normals

  def normal(self, points):
    """(N, 3) unit normals at (N, 3) points, pointing to the pen's side."""
    return self.surface.normal(np.atleast_2d(points) - self._shift)

  def normal_at(self, point):
    """(3,) the unit normal at one (3,) point."""
    return self.surface.normal_at(np.asarray(point) - self._shift)

  def normal_under(self, points):
    """(N, 3) unit normals where the rays through (N, 3) points meet the moved surface (the
    mesh's `normal_under`; `normal` for a surface without it)."""
    under = getattr(self.surface, "normal_under", self.surface.normal)
    return under(np.atleast_2d(points) - self._shift)

  def normal_under_at(self, point):
    """(3,) `normal_under` at one (3,) point."""
    under = getattr(self.surface, "normal_under_at", self.surface.normal_at)
    return under(np.asarray(point) - self._shift)

  def signed_distance(self, points):
    """Metres from the moved surface, positive on the pen's side: (N,), or a float for (3,)."""
    return self.surface.signed_distance(np.asarray(points, dtype=float) - self._shift)

  def steepness_rad(self, points):
    """(N,) angles, radians, between the normal at (N, 3) points and the approach."""
    return self.projection.steepness_rad(self.normal(points))
