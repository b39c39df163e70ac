"""The projection frame: from the layout plane onto a surface, along a direction.

Text is laid out in the writing area's plane as points (u, v), then each is
carried along the direction d until it meets the surface. The layout plane is
perpendicular to d and passes through `origin`; a layout point (u, v) is the
world point origin + u U + v V, and its ray is that point + t d. Along the ray,
t grows toward the surface (the way the pen approaches).

Axes: V is world +y when d is steep (within 45 degrees of vertical), else the
part of world +z orthogonal to d; U = V x (-d). Straight down, d = (0, 0, -1),
gives U = +x and V = +y: layout (x, y) is world (x, y), today's case. Looking
from the robot at a standing mug, d = (0, 1, 0), gives U = +x and V = +z: the
text reads left to right and up is up.
"""

import dataclasses
import functools
import math

import numpy as np

# The steepest a surface may be where the pen writes: the angle between the
# surface normal and the pen's approach (-d). A straight projection stretches
# the text across the slope by 1/cos(angle): 2x at 60 degrees, where the
# letters are already twice as wide on the surface as laid out, and beyond it
# the stretch grows without bound (4x at 75, 11x at 85), while the pen tilted
# along the normal leans more than 60 degrees from its approach.
MAX_STEEPNESS_DEG = 60.0

# A direction whose vertical part is at least cos(45 deg) is "steep": V is then
# world +y's part orthogonal to d, which never vanishes there.
_STEEP = math.cos(math.radians(45.0))


def vector(value, name):
  """(3,) finite float array of `value`, or a ValueError naming `name` and what is accepted."""
  try:
    array = np.asarray(value, dtype=float)
  except (TypeError, ValueError):
    raise ValueError(f"{name} must be three numbers (x, y, z), got {value!r}") from None
  if array.shape != (3,) or not np.all(np.isfinite(array)):
    raise ValueError(f"{name} must be three finite numbers (x, y, z), got {value!r}")
  return array


@dataclasses.dataclass(frozen=True)
class Projection:
  """Layout points (u, v) on a plane perpendicular to `direction`, and their rays.

  Attributes:
    direction: (x, y, z), the way the pen approaches; any non-zero length,
      kept as a unit vector. Straight down by default.
    origin: (x, y, z), metres: the world point of layout (0, 0), on the
      layout plane.
  """
  direction: tuple = (0.0, 0.0, -1.0)
  origin: tuple = (0.0, 0.0, 0.0)

  def __post_init__(self):
    direction = vector(self.direction, "project_along")
    length = float(np.linalg.norm(direction))
    if not length > 1e-12:
      raise ValueError(f"project_along must be a non-zero direction (x, y, z), "
                       f"got {self.direction!r}")
    object.__setattr__(self, "direction", tuple((direction / length).tolist()))
    object.__setattr__(self, "origin", tuple(vector(self.origin, "the projection's origin")))

  @functools.cached_property
  def d(self):
    """(3,) the unit direction of the rays."""
    return np.array(self.direction)

  @functools.cached_property
  def axes(self):
    """(3, 3) rows U, V, d: the layout's axes and the ray direction, orthonormal."""
    d = self.d
    up = np.array([0.0, 1.0, 0.0]) if abs(d[2]) >= _STEEP else np.array([0.0, 0.0, 1.0])
    v = up - (up @ d) * d
    v /= np.linalg.norm(v)
    return np.array([np.cross(v, -d), v, d])

  @property
  def is_down(self):
    """True for straight down: layout (u, v) is world (x, y) shifted by the origin."""
    return self.direction == (0.0, 0.0, -1.0)

  def to_world(self, uv, t=0.0):
    """(N, 3) world points of (N, 2) layout points, moved `t` (m, scalar or (N,)) along d."""
    uv = np.atleast_2d(np.asarray(uv, dtype=float))
    t = np.broadcast_to(np.asarray(t, dtype=float), len(uv))
    return np.asarray(self.origin) + np.column_stack([uv, t]) @ self.axes

  def to_layout(self, points):
    """(N, 3) of (u, v, t) for (N, 3) world points: the inverse of `to_world`.

    u, v are where the point's ray leaves the layout plane and t how far along
    d the point lies from it: ink unrolled onto the layout plane is (u, v).
    """
    points = np.atleast_2d(np.asarray(points, dtype=float))
    return (points - np.asarray(self.origin)) @ self.axes.T

  def steepness_rad(self, normals):
    """(N,) angles, radians, between (N, 3) unit normals and the pen's approach -d."""
    cosine = np.atleast_2d(normals) @ -self.d
    return np.arccos(np.clip(cosine, -1.0, 1.0))

  def check_steepness(self, uv, normals, surface_name):
    """Raises a ValueError when a layout point lands steeper than `MAX_STEEPNESS_DEG`.

    Args:
      uv: (N, 2) layout points.
      normals: (N, 3) unit normals where they land.
      surface_name: what the message calls the surface.
    """
    angles = np.degrees(self.steepness_rad(normals))
    if np.any(angles > MAX_STEEPNESS_DEG):
      worst = int(np.argmax(angles))
      u, v = np.atleast_2d(uv)[worst]
      raise ValueError(f"the {surface_name} is {angles[worst]:.1f} degrees steep at layout point "
                       f"({u:.4f}, {v:.4f}) m, more than the {MAX_STEEPNESS_DEG:g} the pen can "
                       f"follow: move or shrink the text toward where the surface faces the pen")


DOWN = Projection()


def of(surface):
  """The `Projection` a surface is written along: its own, or straight down (the plane, the
  sphere)."""
  return getattr(surface, "projection", DOWN)


def lift_direction(surface):
  """(3,) the unit direction the pen lifts in off `surface`: against its projection, -d."""
  return -of(surface).d


def layout_points(surface, points):
  """(N, 2) layout points (u, v) of (N, 3) world points: where they lie on the layout plane.

  Straight down this is the points' (x, y), taken as they are (no arithmetic:
  the plane's and the sphere's plans stay bit for bit).
  """
  projection = of(surface)
  if projection.is_down and projection.origin == (0.0, 0.0, 0.0):
    return np.asarray(points)[:, :2]
  return projection.to_layout(points)[:, :2]
