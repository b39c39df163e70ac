"""A cylinder: a bottle lying across the desk, a mug standing on it.

A layout point's ray p(t) = P + t d meets the cylinder of axis a through C
and radius R where its part across the axis has length R:
|w + t e|^2 = R^2, with w and e the parts of P - C and d orthogonal to a.
That is A t^2 + 2 B t + c = 0 with A = e.e, B = w.e and c = w.w - R^2, so
t = (-B -+ sqrt(B^2 - A c)) / A: the near root on the outside (convex), the
far one on the inside (concave: the far wall, as the sphere's bowl).
"""

import dataclasses
import functools
import math

import numpy as np

from robowriter_dmc.planning.surfaces import projection as projection_lib

_AXES = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}
# |e|^2 under this: the rays run along the axis and never meet the side.
_PARALLEL = 1e-12


@dataclasses.dataclass(frozen=True)
class Cylinder:
  """A finite cylinder of radius `radius_m` along a world axis, written on its side.

  Attributes:
    centre: (x, y, z), metres: the middle of its written length, on the axis.
    axis: "x", "y" or "z": a bottle lying along x or y, a mug standing (z).
    radius_m: its radius.
    convex: True writes on the outside, False on the inside.
    length_m: its written extent along the axis, centred on `centre` (a label).
    projection: how layout points reach it; straight down by default.
  """
  centre: tuple
  axis: str = "x"
  radius_m: float = 0.04
  convex: bool = True
  length_m: float = 0.2
  projection: projection_lib.Projection = projection_lib.DOWN

  def __post_init__(self):
    if self.axis not in _AXES:
      raise ValueError(f"a cylinder's axis is 'x', 'y' or 'z', got {self.axis!r}")
    if not self.radius_m > 0:
      raise ValueError(f"radius must be positive, got {self.radius_m}")
    if not self.length_m > 0:
      raise ValueError(f"a cylinder's length must be positive, got {self.length_m}")
    centre = projection_lib.vector(self.centre, "the cylinder's centre")
    object.__setattr__(self, "centre", tuple(centre.tolist()))
    if self._across(self.projection.d) @ self._across(self.projection.d) < _PARALLEL:
      raise ValueError(f"projecting along the cylinder's axis ({self.axis}) never meets its side: "
                       f"choose a project_along across it")

  @property
  def _side(self):
    return 1.0 if self.convex else -1.0

  @property
  def _a(self):
    return np.array(_AXES[self.axis])

  def _across(self, vectors):
    """The parts of (..., 3) vectors orthogonal to the axis."""
    vectors = np.asarray(vectors, dtype=float)
    return vectors - (vectors @ self._a)[..., None] * self._a

  def cast(self, uv):
    """(N, 3) points and (N, 3) normals where the rays of (N, 2) layout points meet the
    cylinder, NaN on a miss: a ray that passes farther than the radius from the axis,
    or meets the side beyond the written length."""
    starts = self.projection.to_world(uv)
    t, _ = self._roots(starts)
    points = starts + t[:, None] * self.projection.d
    along = (points - self.centre) @ self._a
    points[np.abs(along) > self.length_m / 2] = np.nan
    return points, self.normal(points)

  def _roots(self, starts):
    """(N,) t of the hits (NaN on a miss), and (N,) how far each ray passes from the axis, m."""
    w, e = self._across(starts - np.asarray(self.centre)), self._across(self.projection.d)
    a, b, c = e @ e, w @ e, (w * w).sum(axis=1) - self.radius_m**2
    discriminant = b * b - a * c
    with np.errstate(invalid="ignore"):
      t = (-b - self._side * np.sqrt(discriminant)) / a
    passing = np.sqrt(np.maximum((w * w).sum(axis=1) - b * b / a, 0.0))
    return t, passing

  def project(self, uv):
    """(N, 3) points of the cylinder on the rays of the (N, 2) layout points `uv`.

    Raises:
      ValueError: if a ray misses the cylinder, or meets it beyond its length.
    """
    uv = np.atleast_2d(np.asarray(uv, dtype=float))
    starts = self.projection.to_world(uv)
    t, passing = self._roots(starts)
    if np.any(passing > self.radius_m * (1 + 1e-12)):
      worst = int(np.argmax(passing))
      raise ValueError(f"layout points up to {passing[worst] - self.radius_m:.4f} m off the "
                       f"cylinder (at ({uv[worst, 0]:.4f}, {uv[worst, 1]:.4f}) m) cannot be "
                       f"projected on a cylinder of radius {self.radius_m} m")
    points = starts + t[:, None] * self.projection.d
    beyond = np.abs((points - self.centre) @ self._a) - self.length_m / 2
    if np.any(beyond > 1e-12):  # a point at the end, but for rounding, is on it
      worst = int(np.argmax(beyond))
      raise ValueError(f"layout points up to {beyond[worst]:.4f} m beyond the cylinder's end "
                       f"(at ({uv[worst, 0]:.4f}, {uv[worst, 1]:.4f}) m): its written length is "
                       f"{self.length_m} m along {self.axis}")
    return points

  def project_point(self, u_m, v_m):
    """(3,) the point of the cylinder on one layout point's ray: `project` for the per-step case.

    Raises:
      ValueError: if the ray misses the cylinder or meets it beyond its length.
    """
    return self.project([[u_m, v_m]])[0]

  def normal(self, points):
    """(N, 3) unit normals at the points, pointing to the pen's side.

    Off the side, a point's is the side's nearest on its radius outside; inside, the
    side's where the point's ray meets it, so that it stays the same as the pen lifts
    along the ray (the radius of a point lifted out of a trough, past the axis, points the
    other way).
    """
    radial = self._across(np.atleast_2d(points) - np.asarray(self.centre))
    if not self.convex:
      onward = np.array(self._onward)
      beside = radial - (radial @ onward)[:, None] * onward
      far = np.sqrt(np.maximum(self.radius_m**2 - (beside * beside).sum(axis=1), 0.0))
      radial = beside + far[:, None] * onward
    return self._side * radial / np.linalg.norm(radial, axis=1, keepdims=True)

  def normal_at(self, point):
    """(3,) the unit normal at one (3,) point: `normal` for the per-step case."""
    offset = self._radial_at(point)
    if not self.convex:  # the side's where the point's ray meets it, in plain floats
      o = self._onward
      along = offset[0] * o[0] + offset[1] * o[1] + offset[2] * o[2]
      beside = [r - along * c for r, c in zip(offset, o)]
      far = math.sqrt(max(self.radius_m**2 - sum(b * b for b in beside), 0.0))
      offset = [b + far * c for b, c in zip(beside, o)]
    scale = self._side / math.sqrt(offset[0]**2 + offset[1]**2 + offset[2]**2)
    return np.array([offset[0] * scale, offset[1] * scale, offset[2] * scale])

  def _radial_at(self, point):
    """[3 floats]: one (3,) point's offset from the axis, across it."""
    offset = [p - c for p, c in zip(point.tolist(), self.centre)]
    offset["xyz".index(self.axis)] = 0.0
    return offset

  @functools.cached_property
  def _onward(self):
    """[3 floats]: the unit direction of the rays across the axis."""
    onward = self._across(self.projection.d)
    return (onward / np.linalg.norm(onward)).tolist()

  def signed_distance(self, points):
    """(N,) metres from the cylinder's side of (N, 3) points, positive on the pen's side;
    a float for one (3,) point. The side runs on past the written length.

    The inside is the half the rays reach, beyond the axis (a trough): on the near side of
    the axis the inside is open, and a point there is its distance from the rims, the two
    lines the half's edges run along, away: lifting out of a trough is not going into it.
    """
    points = np.asarray(points)
    if points.ndim == 1:  # the per-step case: plain floats are faster
      offset = self._radial_at(points)
      radial = math.sqrt(offset[0]**2 + offset[1]**2 + offset[2]**2)
      if self.convex:
        return radial - self.radius_m
      o = self._onward
      before = -(offset[0] * o[0] + offset[1] * o[1] + offset[2] * o[2])
      if before <= 0.0:
        return self.radius_m - radial
      beside = math.sqrt(max(radial**2 - before**2, 0.0))
      return math.hypot(beside - self.radius_m, before)
    radial = self._across(points - np.asarray(self.centre))
    distance = self._side * (np.linalg.norm(radial, axis=1) - self.radius_m)
    if not self.convex:
      onward = np.array(self._onward)
      before = -(radial @ onward)  # how far a point is before the axis, against the rays
      beside = np.linalg.norm(radial + before[:, None] * onward, axis=1)
      rims = np.hypot(beside - self.radius_m, before)
      distance = np.where(before > 0.0, rims, distance)
    return distance

  def steepness_rad(self, points):
    """(N,) angles, radians, between the normal at (N, 3) points and the pen's approach."""
    return self.projection.steepness_rad(self.normal(points))

  @property
  def max_curvature_per_m(self):
    """The largest normal curvature, 1/m: 1/R, around the axis."""
    return 1.0 / self.radius_m

  def writable_region(self, max_steepness_deg=projection_lib.MAX_STEEPNESS_DEG):
    """(u_min, v_min, u_max, v_max), metres: the layout rectangle the pen can write.

    Where the rays meet the side within `max_steepness_deg` (by default
    `projection.MAX_STEEPNESS_DEG`) of facing the pen, along the written
    length. With d across the axis, a ray a distance s from the axis (in the
    layout plane) meets the side where sin(angle) = s / R, inside or out:
    |s| <= R sin(limit). This closed form needs the axis along the layout's
    U or V (projecting across it); other directions are sampled
    (`measures.writable_region`).

    Raises:
      ValueError: if the axis does not lie along U or V.
    """
    axes, a = self.projection.axes, self._a
    along = np.abs(axes[:2] @ a)
    if not np.isclose(along.max(), 1.0, atol=1e-9):
      raise ValueError(f"the closed form needs the cylinder's axis along the layout's u or v; "
                       f"this projection makes it {np.degrees(np.arccos(along.max())):.1f} "
                       f"degrees off: use measures.writable_region")
    centre = self.projection.to_layout(self.centre)[0, :2]
    half = np.empty(2)
    lengthwise = int(np.argmax(along))
    half[lengthwise] = self.length_m / 2
    half[1 - lengthwise] = self.radius_m * math.sin(math.radians(max_steepness_deg))
    return tuple(float(x) for x in (*(centre - half), *(centre + half)))
