"""The planning floor of any surface: the mesh's per-step field and its smoothed normals.

    .venv/bin/python bench/surface_floor.py

Pure numpy and trimesh, a few seconds. On a 64-sided mesh of the 4 cm bottle
(cylinder lying along x, written from above) and a 4 cm icosphere:

- the per-step signed distance (the field) against trimesh's exact
  closest-point query: its worst error over points within 5 mm of the
  writable label, and the time of one call of each, as a ratio, in this run;
- the mesh against the closed-form `Cylinder`: the gap between their points
  and the angle between their normals under the same layout points;
- the pen axis's turn per mm along a path round the bottle at the
  planner's 0.5 mm step, smoothed and raw, against `MAX_NORMAL_TURN_DEG_PER_MM`;
- the largest curvature each reports, and the chord's sag at 0.5 mm.
"""

import time

import numpy as np
import trimesh

from robowriter_dmc.planning import surfaces

_R = 0.04
_CENTRE = (0.0, 0.35, 0.06)
_ALONG_X = [[0, 0, 1], [0, 1, 0], [-1, 0, 0]]  # trimesh's cylinder stands along z
_STEP_M = 0.0005  # the planner's sampling step (plan.plan_strokes)


def bottle_mesh(sections=64):
  """The 4 cm bottle as a `MeshSurface`, and the `Cylinder` it approximates."""
  mesh = trimesh.creation.cylinder(radius=_R, height=0.2, sections=sections)
  return (surfaces.MeshSurface.from_trimesh(mesh, _CENTRE, rotation=_ALONG_X, name="bottle"),
          surfaces.Cylinder(_CENTRE, "x", _R))


def around(surface, v0, v1, u=0.01, step_m=_STEP_M):
  """(N, 3) points of a path across the layout at `u`, from v0 to v1, on `surface`."""
  v = np.arange(v0, v1, step_m / 2)  # half the step in v is about the step on the surface
  return surface.project(np.column_stack([np.full(len(v), u), v]))


def per_mm(mesh_surface, points, raw):
  """(N-1,) the normal's turn along `points`, deg/mm: smoothed, or the raw face normals."""
  if raw:
    _, _, faces = trimesh.proximity.closest_point(mesh_surface.mesh, points)
    return surfaces.normal_turn_deg_per_mm(mesh_surface.mesh.face_normals[faces], points)
  return surfaces.normal_turn_deg_per_mm(mesh_surface.normal(points), points)


def field_error(mesh_surface, region, count=400, within_m=0.005, seed=0):
  """Worst |fast - exact| signed distance over random points near the region, m.

  Points lie within `within_m` of the surface along its normal, at layout points of
  `region` (u_min, v_min, u_max, v_max) at least twice that from its ends in u (nearer the
  bottle's ends, a point inside is closer to the end cap than to the side written on).
  """
  rng = np.random.default_rng(seed)
  margin = np.array([2 * within_m, 0.0])
  uv = rng.uniform(np.add(region[:2], margin), np.subtract(region[2:], margin), (count, 2))
  on = mesh_surface.project(uv)
  points = on + rng.uniform(-within_m, within_m, (count, 1)) * mesh_surface.normal(on)
  exact = mesh_surface.signed_distance(points)
  fast = np.array([mesh_surface.signed_distance(p) for p in points])
  return float(np.abs(fast - exact).max()), points


def timing_us(mesh_surface, points, repeats=5):
  """Microseconds per call of the per-step distance and normal and of the exact query, best of."""
  def best(call, items):
    times = []
    for _ in range(repeats):
      start = time.perf_counter()
      for item in items:
        call(item)
      times.append((time.perf_counter() - start) / len(items))
    return 1e6 * min(times)
  mesh_surface.signed_distance(points[0])  # the field is sampled on first use
  return (best(mesh_surface.signed_distance, points), best(mesh_surface.normal_at, points),
          best(mesh_surface.signed_distance, points[:50, None]))


def main():
  mesh_surface, cylinder = bottle_mesh()
  region = cylinder.writable_region()
  start = time.perf_counter()
  mesh_surface.field  # noqa: B018  sampled here, timed
  print(f"field: {mesh_surface.field.nodes.shape[1]} x {mesh_surface.field.nodes.shape[0]} "
        f"nodes, step {mesh_surface.field.step_m * 1000:.2f} mm, "
        f"sampled in {time.perf_counter() - start:.2f} s")
  error_m, points = field_error(mesh_surface, region)
  fast_us, normal_us, exact_us = timing_us(mesh_surface, points)
  print(f"per-step distance: worst error {error_m * 1e6:.2f} um within 5 mm of the label; "
        f"{fast_us:.1f} us a call (normal_at {normal_us:.1f} us) against trimesh's exact "
        f"{exact_us:.0f} us: {exact_us / fast_us:.0f}x faster")
  uv = np.random.default_rng(1).uniform(region[:2], region[2:], (400, 2))
  gap = np.linalg.norm(mesh_surface.project(uv) - cylinder.project(uv), axis=1).max()
  angle = np.degrees(np.arccos(np.clip((mesh_surface.normal(mesh_surface.project(uv))
                                         * cylinder.normal(cylinder.project(uv))).sum(1), -1, 1)))
  print(f"mesh against Cylinder on the label: points within {gap * 1e6:.1f} um (facet sag "
        f"{_R * (1 - np.cos(np.pi / 64)) * 1e6:.1f} um), normals within {angle.max():.3f} deg")
  path = around(mesh_surface, region[1], region[3])
  smooth, raw = per_mm(mesh_surface, path, raw=False), per_mm(mesh_surface, path, raw=True)
  print(f"pen axis round the bottle at {_STEP_M * 1000} mm: smoothed at most {smooth.max():.2f} "
        f"deg/mm, raw faces {raw.max():.2f} deg/mm (bound "
        f"{surfaces.MAX_NORMAL_TURN_DEG_PER_MM} deg/mm; a true 4 cm circle "
        f"{np.degrees(1 / _R) / 1000:.2f})")
  sphere = surfaces.MeshSurface.from_trimesh(trimesh.creation.icosphere(3, radius=_R),
                                             (0.0, 0.35, 0.06), name="icosphere")
  path = around(sphere, 0.35 - 0.03, 0.35 + 0.03, u=0.005)
  print(f"icosphere (subdivided 3 times, 4 cm): smoothed at most "
        f"{per_mm(sphere, path, raw=False).max():.2f} deg/mm, raw faces "
        f"{per_mm(sphere, path, raw=True).max():.2f} deg/mm")
  kappa = mesh_surface.max_curvature_per_m(region)
  print(f"curvature: mesh {kappa:.2f} 1/m, Cylinder {cylinder.max_curvature_per_m:.2f} 1/m; "
        f"chord sag at {_STEP_M * 1000} mm: {surfaces.chord_sag_m(_STEP_M, kappa) * 1e6:.3f} um")


if __name__ == "__main__":
  main()
