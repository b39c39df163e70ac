"""Curves and polylines in the plane or in space: Bezier evaluation and equidistant resampling.

A *segment* is a Bezier curve given by its control points, an array of shape
(degree + 1, D): two points make a straight line, three a quadratic and four a
cubic Bezier. A stroke is a sequence of segments, end to end.
"""

from math import comb

import numpy as np

# Dense evaluation before arc-length resampling: points per step length, and a
# floor for very short curves. Keeps the chord error of the dense polyline far
# below the sampling step (sub-micrometre for glyph-sized curves).
_DENSITY_PER_STEP = 8
_MIN_DENSE_POINTS = 33


def bezier(control_points, t):
  """Evaluates a Bezier curve of any degree (Bernstein form).

  Args:
    control_points: (degree + 1, D) array.
    t: scalar or (N,) array of curve parameters in [0, 1].

  Returns:
    (N, D) array of points (N = 1 for a scalar `t`).
  """
  control_points = np.asarray(control_points, dtype=float)
  t = np.atleast_1d(np.asarray(t, dtype=float))[:, None]
  degree = len(control_points) - 1
  basis = [comb(degree, i) * t**i * (1.0 - t)**(degree - i) for i in range(degree + 1)]
  return sum(b * p for b, p in zip(basis, control_points))


def polyline_length(points):
  """Length of a polyline given as an (N, D) array, in the points' units."""
  points = np.asarray(points, dtype=float)
  if len(points) < 2:
    return 0.0
  return float(np.linalg.norm(np.diff(points, axis=0), axis=1).sum())


def cumulative_length(points):
  """(N,) arc length from the first point to each point of an (N, D) polyline."""
  steps = np.linalg.norm(np.diff(points, axis=0), axis=1)
  return np.concatenate([[0.0], np.cumsum(steps)])


def resample(points, step):
  """Resamples a polyline at equal arc-length spacing.

  Both end points are kept; the spacing is the largest value not above `step`
  that divides the length evenly.

  Args:
    points: (N, D) polyline.
    step: largest allowed spacing, in the points' units (> 0).

  Returns:
    (M, D) array, M >= 2, points spaced equally along the original polyline.
  """
  if step <= 0:
    raise ValueError(f"step must be positive, got {step}")
  points = np.asarray(points, dtype=float)
  arc = cumulative_length(points)
  count = max(1, int(np.ceil(arc[-1] / step - 1e-9)))
  targets = np.linspace(0.0, arc[-1], count + 1)
  # np.interp needs strictly increasing abscissae: drop repeated points.
  keep = np.concatenate([[True], np.diff(arc) > 0])
  if keep.sum() < 2:
    return np.repeat(points[:1], 2, axis=0)
  return np.stack([np.interp(targets, arc[keep], axis) for axis in points[keep].T], axis=1)


def sample_segment(control_points, step):
  """Equidistant points along one Bezier segment, end points included."""
  control_points = np.asarray(control_points, dtype=float)
  if len(control_points) == 2:
    count = max(1, int(np.ceil(polyline_length(control_points) / step - 1e-9)))
    return control_points[0] + np.linspace(0, 1, count + 1)[:, None] * (
        control_points[1] - control_points[0])
  # The control polygon bounds the curve's length from above.
  bound = polyline_length(control_points)
  dense = max(_MIN_DENSE_POINTS, int(_DENSITY_PER_STEP * bound / step))
  return resample(bezier(control_points, np.linspace(0.0, 1.0, dense)), step)


def sample_stroke(segments, step):
  """Equidistant points along a chain of segments, joints kept exactly once."""
  pieces = [sample_segment(segment, step) for segment in segments]
  return np.concatenate([pieces[0]] + [piece[1:] for piece in pieces[1:]])


def segments_bounds(segments):
  """(min_xy, max_xy) over the control points of segments (bounds the curves)."""
  points = np.concatenate([np.asarray(s, dtype=float) for s in segments])
  return points.min(axis=0), points.max(axis=0)
