"""The per-step fast path of a mesh: its surface sampled along the projection.

The control loop asks for the tip's signed distance and the normal under it
every 2 ms; trimesh's exact closest-point query takes far longer. So the
surface is sampled once on a square grid of layout points (u, v) of step h:
the point S where each node's ray meets the mesh, and the smoothed normal N
there. For a point p:

1. its layout point (u, v) (three dot products), and S, N bilinear there;
2. the distance to the tangent plane there, s = (p - S) . N (which is
   (t_S - t_p) cos(angle) along the ray, the first-order estimate);
3. again at the foot q = p - s N: the layout point of q, S' and N'
   there, and s' = (p - S') . N', until s settles (once near the surface).

Error, against trimesh's exact distance to the faces, for points near the
surface (within a few cm on the pen's side; farther, the foot may fall off
the field and the exact query answers):

    |error| <= h delta / (4 cos(angle)) + (h / cos(angle))^2 kappa / 8

The first term: t along the ray is piecewise linear over the facets, and its
slope jumps by about delta / cos(angle)^2 at an edge where faces meet at
delta; bilinear interpolation rounds that kink by up to a quarter of it over
a cell, times cos(angle) across the surface. The second: the chord's sag
across a cell on the slope (`measures.chord_sag_m`). On the 64-sided 4 cm
bottle at the default grid (0.78 mm), with angle up to 60 degrees: a bound
of 46 um (38 + 8), 25-33 um measured (docs/surfaces.md). A finer field over
the text's bounds (`field_bounds`, `field_step_m`) tightens it as h.
"""

import dataclasses
import math

import numpy as np

# The default grid: the longer side of the field's bounds over this many cells.
DEFAULT_CELLS = 256
# Step 3 repeated until the distance moves less than this, at most so often: near
# the surface once is enough; far from it (a hop's 5 cm) the foot takes a few.
_CONVERGED_M = 1e-7
_REFINEMENTS = 5


@dataclasses.dataclass(frozen=True, eq=False)
class Field:
  """A mesh's surface sampled on a (u, v) grid along its projection.

  Attributes:
    corner: (u, v) of node [0, 0], metres.
    step_m: the grid step.
    nodes: (Nv, Nu, 6) of each node's surface point and smoothed normal,
      NaN where the node's ray meets no face turned to the pen.
    projection: the surface's `Projection`.
  """
  corner: tuple
  step_m: float
  nodes: np.ndarray
  projection: object

  @classmethod
  def sample(cls, surface, bounds, step_m=None):
    """The field of `surface` (anything with `cast` and `projection`) over layout `bounds`.

    Args:
      surface: e.g. a `MeshSurface`.
      bounds: (u_min, v_min, u_max, v_max), metres.
      step_m: the grid step; None: the longer side over `DEFAULT_CELLS`.
    """
    u0, v0, u1, v1 = (float(b) for b in bounds)
    if not (u1 > u0 and v1 > v0):
      raise ValueError(f"a field's bounds are (u_min, v_min, u_max, v_max), got {bounds}")
    step_m = step_m or max(u1 - u0, v1 - v0) / DEFAULT_CELLS
    nu, nv = int(math.ceil((u1 - u0) / step_m)) + 1, int(math.ceil((v1 - v0) / step_m)) + 1
    u, v = np.meshgrid(u0 + step_m * np.arange(nu), v0 + step_m * np.arange(nv))
    points, normals = surface.cast(np.column_stack([u.ravel(), v.ravel()]))
    nodes = np.concatenate([points, normals], axis=1).reshape(nv, nu, 6)
    nodes.flags.writeable = False
    return cls((u0, v0), step_m, nodes, surface.projection)

  def __post_init__(self):
    # Plain floats for the per-step path: numpy's per-call overhead is most of the time.
    axes = self.projection.axes
    object.__setattr__(self, "_rows", [tuple(axes[i].tolist()) for i in range(2)])
    object.__setattr__(self, "_origin", tuple(float(x) for x in self.projection.origin))

  def _layout(self, x, y, z):
    (ox, oy, oz), ((ux, uy, uz), (vx, vy, vz)) = self._origin, self._rows
    x, y, z = x - ox, y - oy, z - oz
    return x * ux + y * uy + z * uz, x * vx + y * vy + z * vz

  def _at(self, u, v):
    """[Sx, Sy, Sz, Nx, Ny, Nz] bilinear at layout (u, v), N unit; None off the field."""
    fu, fv = (u - self.corner[0]) / self.step_m, (v - self.corner[1]) / self.step_m
    j, i = math.floor(fu), math.floor(fv)
    nv, nu = self.nodes.shape[:2]
    if not (0 <= j < nu - 1 and 0 <= i < nv - 1):
      return None
    a, b = fu - j, fv - i
    block = self.nodes[i:i + 2, j:j + 2].reshape(4, 6)
    sx, sy, sz, nx, ny, nz = np.dot(((1 - a) * (1 - b), a * (1 - b), (1 - a) * b, a * b),
                                    block).tolist()
    if math.isnan(sx):  # a corner's ray missed: too near the mesh's edge to interpolate
      return None
    scale = 1.0 / math.sqrt(nx * nx + ny * ny + nz * nz)
    return sx, sy, sz, nx * scale, ny * scale, nz * scale

  def _foot(self, point):
    """(distance, surface row at the foot): steps 1-3 of the module's docstring; None off it."""
    x, y, z = point.tolist()
    row = self._at(*self._layout(x, y, z))
    if row is None:
      return None
    s = math.inf
    for _ in range(_REFINEMENTS):
      sx, sy, sz, nx, ny, nz = row
      previous, s = s, (x - sx) * nx + (y - sy) * ny + (z - sz) * nz
      if abs(s - previous) < _CONVERGED_M:
        break
      row = self._at(*self._layout(x - s * nx, y - s * ny, z - s * nz))
      if row is None:
        return None
    return s, row

  def signed_distance(self, point):
    """Metres from the surface of one (3,) point, positive on the pen's side; None off the field."""
    found = self._foot(point)
    return None if found is None else found[0]

  def normal_at(self, point):
    """(3,) the smoothed unit normal at the foot of one (3,) point; None off the field."""
    found = self._foot(point)
    return None if found is None else np.array(found[1][3:])

  def normal_under(self, point):
    """(3,) the smoothed unit normal where one (3,) point's ray meets the surface, bilinear at
    its layout point (no foot to find); None off the field."""
    row = self._at(*self._layout(*point.tolist()))
    return None if row is None else np.array(row[3:])

  def project_point(self, u_m, v_m):
    """(3,) the surface point on layout (u, v)'s ray, bilinear; None off the field."""
    row = self._at(u_m, v_m)
    return None if row is None else np.array(row[:3])
