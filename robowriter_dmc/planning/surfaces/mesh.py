"""Any triangle mesh: a vase, a car panel, an object a student brings as an STL.

trimesh reads the file and answers the ray and closest-point queries. The
pen's side is the side the faces point to (their winding), so the mesh must
be consistently oriented; it need not be closed (an open panel is fine).

Normals are smoothed (Phong): at a point of a face, the barycentric blend of
the face's corner normals, each the angle-weighted mean of the normals of the
faces round that corner that meet this face at under `_CREASE_DEG`. A pen
following raw face normals would jump at every edge; a crease (a box's edge,
a cylinder's rim) stays sharp rather than bending the normals of the faces
next to it. `field.py` holds the per-step fast path.
"""

import dataclasses
import functools
import io
import math
import os

import numpy as np
import trimesh

from robowriter_dmc.planning.surfaces import field as field_lib
from robowriter_dmc.planning.surfaces import projection as projection_lib

# A student's mesh is untrusted input: refused past these before it is read
# (the bytes) or before anything is built on it (the faces). A binary STL of
# the face cap is 10 MB, an ASCII one about 50 MB; OBJ and PLY lie between.
MAX_MESH_BYTES = 64_000_000
MAX_MESH_FACES = 200_000
_FORMATS = ("stl", "obj", "ply")
# Faces meeting at more than this are a crease the normals do not smooth across.
_CREASE_DEG = 40.0
# Beyond this outside the mesh's bounding box the per-step distance is the box's, m: far
# farther than the 1 cm a contact patch reaches (`contact_patch.HALF_M`) or the pen may go in.
FAR_M = 0.02


def load_mesh(path):
  """The triangle mesh in the STL, OBJ or PLY file at `path`, checked.

  trimesh reads it from the bytes alone: an OBJ's material files and
  textures are not looked for.

  Raises:
    ValueError: naming the file and the problem: missing, too large, not a
      format read here, unreadable, or not a usable triangle mesh (`check_mesh`).
  """
  path = os.fspath(path)
  name = os.path.basename(path)
  extension = os.path.splitext(path)[1].lower().lstrip(".")
  if extension not in _FORMATS:
    raise ValueError(f"mesh {name!r}: a mesh is an .stl, .obj or .ply file, got {extension!r}")
  if not os.path.isfile(path):
    raise ValueError(f"mesh {name!r}: no such file ({path})")
  if os.path.getsize(path) > MAX_MESH_BYTES:
    raise ValueError(f"mesh {name!r}: {os.path.getsize(path) / 1e6:.1f} MB is more than the "
                     f"{MAX_MESH_BYTES / 1e6:g} MB a mesh may be: simplify it")
  with open(path, "rb") as f:
    data = f.read(MAX_MESH_BYTES + 1)  # a file that grew since: still no more than this
  if len(data) > MAX_MESH_BYTES:
    raise ValueError(f"mesh {name!r}: more than the {MAX_MESH_BYTES / 1e6:g} MB a mesh may be")
  try:
    mesh = trimesh.load_mesh(io.BytesIO(data), file_type=extension, process=True)
  except Exception as error:  # trimesh's loaders raise anything on a bad file
    raise ValueError(f"mesh {name!r} does not load as {extension.upper()}: {error}") from None
  return check_mesh(mesh, name)


def check_mesh(mesh, name="the mesh"):
  """`mesh` if it is a usable triangle mesh, else a ValueError naming `name` and the problem.

  Usable: a `trimesh.Trimesh` with faces, no more than `MAX_MESH_FACES`,
  finite vertices, and consistently wound faces, which the pen's side, the
  smoothed normals and the signed distance all rely on. It need not be
  watertight: the surface is where the text lands, not a solid.
  """
  if isinstance(mesh, trimesh.Scene):  # several parts in one file: written on as one
    mesh = mesh.to_mesh() if mesh.geometry else trimesh.Trimesh()
  if not isinstance(mesh, trimesh.Trimesh):
    raise ValueError(f"mesh {name!r} is not a triangle mesh (got {type(mesh).__name__}: "
                     f"a point cloud or lines?)")
  if len(mesh.faces) == 0:
    raise ValueError(f"mesh {name!r} has no faces")
  if len(mesh.faces) > MAX_MESH_FACES:
    raise ValueError(f"mesh {name!r} has {len(mesh.faces)} faces, more than the "
                     f"{MAX_MESH_FACES} a mesh may have: decimate it")
  if not np.all(np.isfinite(mesh.vertices)):
    raise ValueError(f"mesh {name!r} has vertices that are not finite numbers")
  if not mesh.is_winding_consistent:
    raise ValueError(f"mesh {name!r} is not consistently oriented (its faces' windings "
                     f"disagree), so which side the pen is on is unknown: repair it "
                     f"(trimesh.repair.fix_winding) and point its faces toward the pen")
  return mesh


def _pose(position, rotation, yaw_rad, scale):
  """The 4x4 transform: scale, then rotate (a 3x3 `rotation`, or `yaw_rad` about z), then move."""
  if rotation is not None and yaw_rad:
    raise ValueError("give a mesh's rotation or its yaw, not both")
  if rotation is None:
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    rotation = [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
  rotation = np.asarray(rotation, dtype=float)
  if rotation.shape != (3, 3) or not np.allclose(rotation @ rotation.T, np.eye(3), atol=1e-6) \
      or not np.linalg.det(rotation) > 0:
    raise ValueError(f"a mesh's rotation is a 3x3 rotation matrix, got {rotation.tolist()}")
  if not (np.isfinite(scale) and scale > 0):
    raise ValueError(f"a mesh's scale must be positive, got {scale}")
  transform = np.eye(4)
  transform[:3, :3] = scale * rotation
  transform[:3, 3] = projection_lib.vector(position, "the mesh's position")
  return transform


def corner_normals(mesh, crease_deg=_CREASE_DEG):
  """(F, 3, 3) unit normals at each face's corners, smoothed across edges under `crease_deg`.

  A corner's normal is the mean of the normals of the faces round its
  vertex, weighted by their angle there, over those within `crease_deg` of
  this face.
  """
  faces, normals = mesh.faces, mesh.face_normals
  vertex_of = faces.ravel()  # corner c = 3 f + k
  order = np.argsort(vertex_of, kind="stable")
  counts = np.bincount(vertex_of, minlength=len(mesh.vertices))
  starts = np.cumsum(counts) - counts
  group = counts[vertex_of]  # each corner meets this many corners at its vertex
  left = np.repeat(np.arange(len(vertex_of)), group)
  k = np.arange(len(left)) - np.repeat(np.cumsum(group) - group, group)
  right = order[starts[vertex_of[left]] + k]
  near = (normals[left // 3] * normals[right // 3]).sum(axis=1) >= math.cos(
      math.radians(crease_deg))
  left, right = left[near], right[near]
  weights = mesh.face_angles.ravel()[right]
  summed = np.column_stack([np.bincount(left, weights * normals[right // 3, i],
                                        minlength=len(vertex_of)) for i in range(3)])
  summed /= np.maximum(np.linalg.norm(summed, axis=1, keepdims=True), 1e-300)
  return summed.reshape(-1, 3, 3)


@dataclasses.dataclass(frozen=True, eq=False)
class MeshSurface:
  """A triangle mesh in the world frame, written on the side its faces point to.

  Build it with `from_file` or `from_trimesh`, which pose and check it.

  Attributes:
    mesh: the posed `trimesh.Trimesh`, world frame, metres.
    projection: how layout points reach it; straight down by default.
    name: what messages call it (the file's name).
    field_bounds: (u_min, v_min, u_max, v_max) of the layout over which the
      per-step field is sampled; None: the mesh's whole footprint.
    field_step_m: that field's grid step; None: the footprint's longer side
      over `field.DEFAULT_CELLS`.
  """
  mesh: trimesh.Trimesh
  projection: projection_lib.Projection = projection_lib.DOWN
  name: str = "the mesh"
  field_bounds: tuple = None
  field_step_m: float = None

  def __post_init__(self):
    check_mesh(self.mesh, self.name)

  @classmethod
  def from_file(cls, path, position=(0.0, 0.0, 0.0), rotation=None, yaw_rad=0.0, scale=1.0,
                projection=projection_lib.DOWN, **field):
    """The mesh in `path` (STL, OBJ or PLY), scaled, rotated (3x3 or yaw) and moved, m.

    Raises:
      ValueError: naming the file, when it is missing, unreadable or unusable.
    """
    mesh = load_mesh(path)
    mesh.apply_transform(_pose(position, rotation, yaw_rad, scale))
    return cls(mesh, projection, os.path.basename(os.fspath(path)), **field)

  @classmethod
  def from_trimesh(cls, mesh, position=(0.0, 0.0, 0.0), rotation=None, yaw_rad=0.0, scale=1.0,
                   projection=projection_lib.DOWN, name="the mesh", **field):
    """A copy of the in-memory `trimesh.Trimesh` `mesh`, posed as `from_file` poses a file's."""
    mesh = check_mesh(mesh, name).copy()
    mesh.apply_transform(_pose(position, rotation, yaw_rad, scale))
    return cls(mesh, projection, name, **field)

  @functools.cached_property
  def corner_normals(self):
    """(F, 3, 3) the smoothed normals at each face's corners."""
    return corner_normals(self.mesh)

  @functools.cached_property
  def _t_start(self):
    """A t before the whole mesh along d: rays start there."""
    return float(self.projection.to_layout(self.mesh.vertices)[:, 2].min()) - 1e-3

  def smoothed_normals(self, faces, points):
    """(N, 3) smoothed unit normals at (N, 3) points on the (N,) faces."""
    weights = trimesh.triangles.points_to_barycentric(self.mesh.triangles[faces], points)
    blended = np.einsum("nk,nki->ni", weights, self.corner_normals[faces])
    return blended / np.linalg.norm(blended, axis=1, keepdims=True)

  def cast(self, uv):
    """(N, 3) points and (N, 3) smoothed normals where the rays of (N, 2) layout points
    first meet a face turned to the pen; NaN where they meet none (`hits`)."""
    return self.hits(uv)[:2]

  def hits(self, uv):
    """Where the rays of (N, 2) layout points first meet a face turned to the pen.

    Faces turned away (the back of an open panel, the near wall of a tube
    seen from outside when written inside) are passed through, as the
    cylinder's concave side is.

    Returns:
      (N, 3) points, (N, 3) smoothed normals and (N,) face indices; NaN and
      -1 where a ray meets no such face.
    """
    uv = np.atleast_2d(np.asarray(uv, dtype=float))
    d = self.projection.d
    starts = self.projection.to_world(uv, self._t_start)
    faces, rays, locations = self.mesh.ray.intersects_id(
        starts, np.tile(d, (len(uv), 1)), multiple_hits=True, return_locations=True)
    front = self.mesh.face_normals[faces] @ d < 0
    faces, rays, locations = faces[front], rays[front], locations[front]
    t = ((locations - starts[rays]) * d).sum(axis=1)
    order = np.lexsort((t, rays))
    first = order[np.unique(rays[order], return_index=True)[1]]
    points, normals = np.full((len(uv), 3), np.nan), np.full((len(uv), 3), np.nan)
    hit_faces = np.full(len(uv), -1)
    points[rays[first]], hit_faces[rays[first]] = locations[first], faces[first]
    if len(first):
      normals[rays[first]] = self.smoothed_normals(faces[first], locations[first])
    return points, normals, hit_faces

  def project(self, uv):
    """(N, 3) points of the mesh on the rays of the (N, 2) layout points `uv`.

    Raises:
      ValueError: naming the mesh and where, if a ray meets no face turned to the pen.
    """
    uv = np.atleast_2d(np.asarray(uv, dtype=float))
    points, _, faces = self.hits(uv)
    missed = faces < 0
    if np.any(missed):
      (u0, v0), (u1, v1) = uv[missed].min(axis=0), uv[missed].max(axis=0)
      raise ValueError(f"mesh {self.name!r} has no faces under {missed.sum()} of the "
                       f"{len(uv)} layout points, in u {u0:.4f}..{u1:.4f} m, v {v0:.4f}.."
                       f"{v1:.4f} m (or only faces turned away from the pen there)")
    return points

  def _closest(self, points):
    """(N, 3) closest points on the mesh to (N, 3) points, their distances and faces."""
    return trimesh.proximity.closest_point(self.mesh, np.atleast_2d(points))

  def normal(self, points):
    """(N, 3) smoothed unit normals at (N, 3) points on the surface, pointing to the pen's side.

    Each is the normal at the point's closest point on the mesh (off the surface the pen's
    axis follows `normal_under` instead).
    """
    closest, _, faces = self._closest(points)
    return self.smoothed_normals(faces, closest)

  def normal_under(self, points):
    """(N, 3) smoothed unit normals where the rays through (N, 3) points meet the mesh.

    The pen's axis (`episode.pen_axes`): on the surface `normal`, and off it the normal under
    the point along the projection, the same all along a lift (along the ray) and as smooth
    across a hop as the surface under it. The closest point's normal is neither, off a faceted
    mesh: 5 cm out (a hop's height) the closest point keeps to an edge or a vertex over the
    wedge of space nearest it, then sweeps across a face (0, then 15 rad/m, along a hop over
    the vase), and the field's foot, the per-step form of it, turns another way. Where a ray
    meets no face turned to the pen, `normal`'s.
    """
    points = np.atleast_2d(np.asarray(points, dtype=float))
    _, normals, faces = self.hits(self.projection.to_layout(points)[:, :2])
    missed = faces < 0
    if np.any(missed):
      normals[missed] = self.normal(points[missed])
    return normals

  def normal_under_at(self, point):
    """(3,) `normal_under` at one (3,) point, from the per-step field (exact off it)."""
    normal = self.field.normal_under(point)
    return self.normal_under(point[None])[0] if normal is None else normal

  def signed_distance(self, points):
    """(N,) metres from the mesh of (N, 3) points, positive on the pen's side.

    The exact distance to the faces (trimesh's closest point), signed by the
    smoothed normal there. A float for one (3,) point, from the per-step field
    (`field.py`: its bound there); outside the field, exact within
    `FAR_M` of the mesh's bounding box, and beyond it the distance to the box:
    a lower bound, positive (nothing there is in the material), for the arm's
    approach and return, which trimesh's query (4 ms) made 15 times slower
    than the plane's.
    """
    points = np.asarray(points, dtype=float)
    if points.ndim == 1:
      distance = self.field.signed_distance(points)
      if distance is not None:
        return distance
      low, high = self._box
      gap = math.sqrt(sum(max(lo - p, 0.0, p - hi)**2
                          for lo, p, hi in zip(low, points.tolist(), high)))
      return gap if gap > FAR_M else float(self.signed_distance(points[None])[0])
    closest, distance, faces = self._closest(points)
    side = np.sign(((points - closest) * self.smoothed_normals(faces, closest)).sum(axis=1))
    return side * distance

  def normal_at(self, point):
    """(3,) the smoothed unit normal at one (3,) point: `normal` from the per-step field."""
    normal = self.field.normal_at(point)
    return self.normal(point[None])[0] if normal is None else normal

  def project_point(self, u_m, v_m):
    """(3,) the point on one layout point's ray: `project` from the per-step field.

    Raises:
      ValueError: if the ray meets no face (outside the field, `project` decides).
    """
    point = self.field.project_point(u_m, v_m)
    return self.project([[u_m, v_m]])[0] if point is None else point

  def steepness_rad(self, points):
    """(N,) angles, radians, between the smoothed normal at (N, 3) points and the approach."""
    return self.projection.steepness_rad(self.normal(points))

  @functools.cached_property
  def _box(self):
    """The mesh's bounding box, as two (3,) lists of floats (the per-step case's)."""
    return tuple(self.mesh.bounds.tolist())

  @functools.cached_property
  def footprint(self):
    """(u_min, v_min, u_max, v_max) of the mesh seen along d, metres."""
    uv = self.projection.to_layout(self.mesh.vertices)[:, :2]
    return (*uv.min(axis=0), *uv.max(axis=0))

  @functools.cached_property
  def field(self):
    """The per-step `field.Field`, sampled over `field_bounds` when first used."""
    return field_lib.Field.sample(self, self.field_bounds or self.footprint, self.field_step_m)

  def max_curvature_per_m(self, bounds=None):
    """The largest normal curvature, 1/m, over the edges whose ends lie in layout `bounds`.

    Each edge's is the angle between its ends' smoothed normals over its
    length (1/R on a faceted circle of radius R), both ends' normals those
    of the same face, so a crease, which the smoothing keeps, adds nothing.
    `bounds` is (u_min, v_min, u_max, v_max); None: the whole mesh.
    """
    faces, corners = self.mesh.faces, self.corner_normals
    ends, normals = [], []
    for a, b in ((0, 1), (1, 2), (2, 0)):  # each face's three edges, corner to corner
      ends.append(np.stack([faces[:, a], faces[:, b]], axis=1))
      normals.append(np.stack([corners[:, a], corners[:, b]], axis=1))
    ends, normals = np.concatenate(ends), np.concatenate(normals)
    vertices = self.mesh.vertices[ends]
    if bounds is not None:
      uv = self.projection.to_layout(vertices.reshape(-1, 3))[:, :2].reshape(-1, 2, 2)
      inside = np.all((uv >= bounds[:2]) & (uv <= bounds[2:]), axis=(1, 2))
      vertices, normals = vertices[inside], normals[inside]
    if not len(vertices):
      raise ValueError(f"mesh {self.name!r} has no edges in the layout bounds {bounds}")
    cosine = np.clip((normals[:, 0] * normals[:, 1]).sum(axis=1), -1.0, 1.0)
    length = np.linalg.norm(vertices[:, 1] - vertices[:, 0], axis=1)
    return float((np.arccos(cosine) / np.maximum(length, 1e-12)).max())
