"""What bounds writing on a curved surface: the chord's sag, the pen axis's turn, the region.

- The planner samples each stroke every h along the layout and joins the
  samples with straight chords. On a surface whose largest normal curvature
  is kappa, a chord of length h leaves the surface by at most its sagitta,
  h^2 kappa / 8 (notebook 03's h^2/8R, with kappa = 1/R on a sphere).
- The pen is held along the normal, so its axis turns as fast as the normal
  does along the path: `normal_turn_deg_per_mm`, under
  `MAX_NORMAL_TURN_DEG_PER_MM`.
- The writable region is the layout rectangle whose rays meet the surface
  within `projection.MAX_STEEPNESS_DEG` of facing the pen.
"""

import math

import numpy as np

from robowriter_dmc.planning.surfaces import projection as projection_lib

# The fastest the pen axis may turn along the path, degrees per mm. A smooth
# surface of radius R turns it by 180 / (pi R) degrees per mm: 1.43 on the
# 4 cm bottle and mug of issue 20, this bound at R = 19 mm. Raw face normals
# of a mesh fail it at every edge: a 64-sided 4 cm cylinder's faces meet at
# 5.6 degrees, one jump within a 0.5 mm sampling step, 11 degrees per mm.
MAX_NORMAL_TURN_DEG_PER_MM = 3.0


def chord_sag_m(step_m, curvature_per_m):
  """The most a chord of length `step_m` leaves a surface of curvature `curvature_per_m`, m.

  The sagitta of a circle's arc of radius 1/kappa under a chord h, to
  leading order h^2 kappa / 8 (exact: R - sqrt(R^2 - h^2/4), which it
  exceeds by under 1% while h < R/2). On the convex side the chord cuts into
  the surface by this much, on the concave side it floats above it.
  """
  return np.square(step_m) * np.asarray(curvature_per_m) / 8.0


def normal_turn_deg_per_mm(normals, points):
  """(N-1,) the angle between successive normals along a polyline, degrees per mm of path.

  Args:
    normals: (N, 3) unit normals at the points (the pen axis wanted there).
    points: (N, 3) the polyline on the surface, metres.
  """
  normals, points = np.asarray(normals, dtype=float), np.asarray(points, dtype=float)
  cosine = np.clip((normals[1:] * normals[:-1]).sum(axis=1), -1.0, 1.0)
  length_mm = 1000.0 * np.linalg.norm(np.diff(points, axis=0), axis=1)
  return np.degrees(np.arccos(cosine)) / np.maximum(length_mm, 1e-12)


def largest_rectangle(mask):
  """(i0, j0, i1, j1), inclusive, of the largest all-true rectangle of a 2-D bool mask, or None.

  The histogram method: row by row, each column's run of trues above, and the
  widest bar under each height from a stack.
  """
  best, heights = (0, None), np.zeros(mask.shape[1], dtype=int)
  for i, row in enumerate(mask):
    heights = np.where(row, heights + 1, 0)
    stack = []  # columns of rising heights
    for j, height in enumerate([*heights.tolist(), 0]):
      start = j
      while stack and stack[-1][1] >= height:
        start, top = stack.pop()
        if top * (j - start) > best[0]:
          best = (top * (j - start), (i - top + 1, start, i, j - 1))
      stack.append((start, height))
  return best[1]


def writable_region(surface, bounds, step_m,
                    max_steepness_deg=projection_lib.MAX_STEEPNESS_DEG):
  """(u_min, v_min, u_max, v_max), m: the largest layout rectangle the pen can write, sampled.

  Every node of a grid of `step_m` over the rectangle, corners included,
  meets the surface within the steepness limit; between nodes it is not
  checked, so a step of a few mm suits a smooth surface.

  Args:
    surface: a surface with `cast(uv)` (points and normals, NaN on a miss)
      and `projection`.
    bounds: (u_min, v_min, u_max, v_max) to search, metres.
    step_m: the grid step.
    max_steepness_deg: the steepest the surface may be, degrees: the
      projection's limit, or less for a pen tilted along the normal.

  Raises:
    ValueError: if no node there is writable.
  """
  u0, v0, u1, v1 = bounds
  u = u0 + step_m * np.arange(int(math.floor((u1 - u0) / step_m)) + 1)
  v = v0 + step_m * np.arange(int(math.floor((v1 - v0) / step_m)) + 1)
  uu, vv = np.meshgrid(u, v)
  _, normals = surface.cast(np.column_stack([uu.ravel(), vv.ravel()]))
  with np.errstate(invalid="ignore"):
    angles = surface.projection.steepness_rad(np.nan_to_num(normals, nan=0.0))
  writable = ~np.isnan(normals[:, 0]) & (angles <= math.radians(max_steepness_deg))
  rectangle = largest_rectangle(writable.reshape(uu.shape))
  if rectangle is None:
    raise ValueError(f"no part of the surface in layout {tuple(bounds)} faces the pen within "
                     f"{max_steepness_deg:g} degrees")
  i0, j0, i1, j1 = rectangle
  return (float(u[j0]), float(v[i0]), float(u[j1]), float(v[i1]))
