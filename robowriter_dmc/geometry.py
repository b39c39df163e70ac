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


def catmull_rom_beziers(points, alpha=0.5):
  """Cubic Bezier segments of a Catmull-Rom spline through a polyline's points.

  Repeated consecutive points are dropped first. Knots are spaced by
  d_i = |p_{i+1} - p_i|^alpha; alpha = 0.5 (centripetal) hugs the polyline at
  sharp turns and has no cusp or self-intersection within a segment (Yuksel et
  al. 2011). The tangent at an inner point, per unit knot, is that of the
  parabola through it and its neighbours at their knots (Barry-Goldman):
  m_i = (p_i - p_{i-1}) / d_{i-1} - (p_{i+1} - p_{i-1}) / (d_{i-1} + d_i)
  + (p_{i+1} - p_i) / d_i. Segment i, lasting d_i, then has the control points
  p_i, p_i + m_i d_i / 3, p_{i+1} - m_{i+1} d_i / 3, p_{i+1}: consecutive
  segments share the tangent direction at their join. At each end the tangent
  runs along the end chord, m_0 = (p_1 - p_0) / d_0, as if a point were
  mirrored beyond the end: a stroke starts and ends heading the way its median
  does, and overshoots the points' bounding box less than with a
  zero-curvature end.

  Args:
    points: (N, D) array, the polyline.
    alpha: knot exponent: 0 uniform, 0.5 centripetal, 1 chordal.

  Returns:
    A list of (4, D) control-point arrays, end to end through every distinct
    point; a single (2, D) straight segment for two distinct points; empty for
    fewer.
  """
  points = np.asarray(points, dtype=float)
  keep = np.concatenate([[True], np.any(np.diff(points, axis=0) != 0, axis=1)])
  points = points[keep]
  if len(points) < 2:
    return []
  if len(points) == 2:
    return [points.copy()]
  chords = np.diff(points, axis=0)
  knots = np.linalg.norm(chords, axis=1)**alpha
  velocity = chords / knots[:, None]
  tangents = np.empty_like(points)
  tangents[1:-1] = (velocity[:-1] + velocity[1:]
                    - (points[2:] - points[:-2]) / (knots[:-1] + knots[1:])[:, None])
  tangents[0], tangents[-1] = velocity[0], velocity[-1]
  handles = knots[:, None] / 3.0
  starts, ends = points[:-1], points[1:]
  controls = np.stack([starts, starts + tangents[:-1] * handles,
                       ends - tangents[1:] * handles, ends], axis=1)
  return list(controls)
