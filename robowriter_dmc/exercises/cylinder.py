"""Exercises on a bottle: a layout point straight down onto a cylinder, and the sag of its chords.

The planner samples a stroke along the layout, projects the samples onto the
side and joins them with straight chords. On a cylinder of radius R a chord
leaves the side by at most its sag, about h^2/8R with h the arc between its
ends round the side (`measures.chord_sag_m`): across the axis that is the
layout step over cos(slope), along the axis the side is straight and nothing
sags.
"""

import math
import numbers

import numpy as np

from robowriter_dmc.exercises import checking
from robowriter_dmc.planning import geometry
from robowriter_dmc.planning import surfaces

_TOLERANCE_M = 1e-9
_CASES = 24
# A sag is right within 0.1 nm, or one part in 10^7 of itself.
_SAG_TOLERANCE_M, _SAG_RELATIVE = 1e-10, 1e-7
_OTHER_AXIS = {"x": "y", "y": "x"}


def _side(convex):
  return "outside (convex)" if convex else "inside (concave)"


def _projection_cases():
  """(x, y, centre, radius_m, axis, convex): bottles along x and y, outside and inside.

  Each point lies 0.1 R to 0.7 R from the axis across it and as far along it,
  within 0.99 R of the centre's vertical: every wrong formula the hints name
  (the other axis, the sphere's) still has a real answer there.
  """
  rng = np.random.default_rng(3)
  for number in range(_CASES):
    radius_m = float(rng.choice([0.02, 0.04, 0.1]))
    axis, convex = "xy"[number % 2], number % 4 < 2
    centre = (float(rng.uniform(-0.1, 0.1)), float(rng.uniform(0.3, 0.4)),
              float(rng.uniform(0.1, 0.2)))
    across = float(rng.uniform(0.1, 0.7) * radius_m * rng.choice([-1.0, 1.0]))
    along = float(rng.uniform(0.1, 0.7) * radius_m * rng.choice([-1.0, 1.0]))
    dx, dy = (along, across) if axis == "x" else (across, along)
    yield centre[0] + dx, centre[1] + dy, centre, radius_m, axis, convex


def reference_point(x, y, centre, radius_m, axis, convex):
  """(3,) the point of `surfaces.Cylinder`'s side straight under (or over) the layout point."""
  return surfaces.Cylinder(centre, axis, radius_m, convex).project([[x, y]])[0]


def _projection_hint(x, y, centre, radius_m, axis, convex, point, expected):
  """Why `point` is not `expected`, when it is a mistake the checker knows; else ""."""
  if np.abs(point[:2] - expected[:2]).max() > _TOLERANCE_M:
    return (": straight down keeps the layout point's own x and y; only the height z is "
            "found")
  z = point[2]
  if abs(z - reference_point(x, y, centre, radius_m, axis, not convex)[2]) <= _TOLERANCE_M:
    return (": that is the other side of the cylinder: the outside is the root above the "
            "axis, c_z + sqrt(...), the inside (the far wall, as in a bowl) the one below")
  other = _OTHER_AXIS[axis]
  if abs(z - reference_point(x, y, centre, radius_m, other, convex)[2]) <= _TOLERANCE_M:
    return (f": that is a cylinder along {other}. Along its axis ({axis}) a cylinder does not "
            f"curve, so {axis} does not change the height; the offset that counts is "
            f"{other} - c_{other}, across the axis")
  sphere = surfaces.Sphere(centre, radius_m, convex).project([[x, y]])[0, 2]
  if abs(z - sphere) <= _TOLERANCE_M:
    return (": that is the sphere's formula, with both offsets: a cylinder curves only across "
            "its axis")
  return ""


def check_cylinder_projection(project):
  """Checks a student's projection straight down (or up) onto a cylinder lying on the desk.

  Args:
    project: function (x, y, centre, radius_m, axis, convex) -> (3,) the
      point (x, y, z), metres, of the side of a cylinder of radius
      `radius_m` along `axis` ("x" or "y") through `centre` = (cx, cy, cz)
      under (or over) the layout point (x, y), on the written side: the
      outside (convex, a bottle) or the inside (concave, the far wall).

  Returns:
    A `Verdict`.
  """
  def check():
    for x, y, centre, radius_m, axis, convex in _projection_cases():
      raw = checking.call(project, x, y, centre, radius_m, axis, convex)
      where = (f"for (x, y) = ({x:.3f}, {y:.3f}) m on the {_side(convex)} of a cylinder of "
               f"radius {radius_m:g} m along {axis} through ({centre[0]:.3f}, {centre[1]:.3f}, "
               f"{centre[2]:.3f}) m")
      if isinstance(raw, (numbers.Real, np.ndarray)) and np.ndim(raw) == 0:
        raise checking.Failed(f"{where}, your function returned one number, "
                              f"{checking.describe(raw)}: return the point on the side itself, "
                              "(x, y, z)")
      try:
        values = np.asarray(raw, dtype=float)
      except (TypeError, ValueError):
        values = None  # as_array says what is wrong with it
      if values is not None and values.shape == (3,) and not np.all(np.isfinite(values)):
        raise checking.Failed(f"{where}, your point is {checking.describe(values)}: a square "
                              "root of a negative number? The layout point is within the radius "
                              "of the axis, measured across it from the centre")
      point = checking.as_array(raw, (3,), "your point")
      expected = reference_point(x, y, centre, radius_m, axis, convex)
      if np.abs(point - expected).max() > _TOLERANCE_M:
        raise checking.Failed(
            f"{where}, your point is {checking.describe(point)}, expected "
            f"{checking.describe(expected)}"
            + _projection_hint(x, y, centre, radius_m, axis, convex, point, expected))
    return (f"your points match surfaces.Cylinder at {_CASES} layout points, on bottles along x "
            "and y, outside and inside, within 1 nm")
  return checking.run("cylinder projection", check)


# -- the chord's sag -----------------------------------------------------------------

def _across_layout(centre, radius_m, axis, offset_m, start_deg, stop_deg):
  """(2, 2) the ends of a layout segment across the axis, from `start_deg` to `stop_deg` of
  slope (signed, from the top), `offset_m` along the axis from the centre."""
  along, across = "xy".index(axis), "xy".index(_OTHER_AXIS[axis])
  ends = np.zeros((2, 2))
  ends[:, along] = centre[along] + offset_m
  ends[:, across] = centre[across] + radius_m * np.sin(np.radians([start_deg, stop_deg]))
  return ends


def _sag_cases():
  """(what, centre, radius_m, axis, (N, 2) layout samples): strokes as the planner samples them.

  Across the axis over the whole band the pen writes (the worst chord at the
  band's edge, where the arc step is twice the layout step), along the axis
  (nothing sags), then diagonal, uneven and folded strokes.
  """
  steepest = surfaces.MAX_STEEPNESS_DEG
  bottle, small = (0.0, 0.35, 0.14), (0.05, 0.4, 0.12)
  yield ("a stroke across a 4 cm bottle along x, over its whole 60-degree band, sampled every "
         "2 mm along the layout", bottle, 0.04, "x",
         geometry.resample(_across_layout(bottle, 0.04, "x", 0.01, -steepest, steepest), 0.002))
  yield ("a stroke across a 2 cm bottle along y, from its top to 60 degrees down its side, "
         "every 5 mm", small, 0.02, "y",
         geometry.resample(_across_layout(small, 0.02, "y", -0.02, 0.0, steepest), 0.005))
  along = np.array([[-0.06, 0.35 + 0.02], [0.06, 0.35 + 0.02]])
  yield ("a stroke along the axis of a 4 cm bottle along x, 20 mm off its top, every 2 mm",
         bottle, 0.04, "x", geometry.resample(along, 0.002))
  diagonal = np.array([[-0.03, 0.35 - 0.03], [0.03, 0.35 + 0.03]])
  yield ("a diagonal stroke, 45 degrees to the axis of a 4 cm bottle along x, every 3 mm",
         bottle, 0.04, "x", geometry.resample(diagonal, 0.003))
  rng = np.random.default_rng(6)
  across = np.sort(rng.uniform(-0.035, 0.035, 24))
  yield ("a stroke across a 4 cm bottle along y, sampled unevenly (0 to 6 mm apart)", bottle,
         0.04, "y", np.column_stack([across, np.full_like(across, 0.36)]))
  folded = np.array([[0.02, 0.35 + 0.035], [0.02, 0.35 - 0.01], [-0.04, 0.35 - 0.01]])
  yield ("an L on a 6 cm bottle along x: down across the axis, then along it, every 1 mm",
         bottle, 0.06, "x", geometry.resample(folded, 0.001))
  yield ("the planner's own 0.5 mm step, across a 4 cm bottle along x", bottle, 0.04, "x",
         geometry.resample(_across_layout(bottle, 0.04, "x", 0.0, -steepest, steepest), 0.0005))


def chord_sags_m(points, centre, radius_m, axis):
  """(N-1,) how far each chord between consecutive (N, 3) points of the side leaves it, m.

  Both ends of a chord are on the side, so its part across the axis is the
  chord of a circle of radius R, and its middle is the farthest from the side.
  """
  points = np.asarray(points, dtype=float)
  midpoints = (points[1:] + points[:-1]) / 2
  return np.abs(surfaces.Cylinder(centre, axis, radius_m).signed_distance(midpoints))


def reference_worst_sag_m(points, centre, radius_m, axis):
  """The largest of `chord_sags_m`, m: the worst sag of the chords between the points."""
  return float(chord_sags_m(points, centre, radius_m, axis).max())


def _um(sag_m):
  """A sag in micrometres, for messages: rounding's 1e-12 m is 0."""
  return "0 um" if abs(sag_m) < 1e-12 else f"{sag_m * 1e6:.4g} um"


def _sag_matches(got, expected):
  return abs(got - expected) <= _SAG_TOLERANCE_M + _SAG_RELATIVE * abs(expected)


def _sag_hint(got, points, centre, radius_m, axis):
  """Why the sag `got` is wrong, when it is a mistake the checker knows; else ""."""
  chords = np.diff(points, axis=0)
  chord = np.linalg.norm(chords, axis=1)
  layout_step = np.linalg.norm(chords[:, :2], axis=1)  # seen from above
  sags = chord_sags_m(points, centre, radius_m, axis)
  other = _OTHER_AXIS[axis]
  cylinder = surfaces.Cylinder(centre, axis, radius_m)
  slope = np.degrees(np.arccos(np.clip(np.abs(cylinder.normal(points)[:, 2]), 0.0, 1.0))).max()
  other_sags = chord_sags_m(points, centre, radius_m, other)
  leading = chord.max()**2 / (8 * radius_m)
  hints = (
      (-sags.max(), ": your sag is negative; on the outside the chord cuts into the side, and "
       "the sag is how far: a distance, at least 0"),
      (layout_step.max()**2 / (8 * radius_m),
       f": that is h^2/8R with h = {1e3 * layout_step.max():.3g} mm, the step seen from above "
       f"(the layout step). Round the side the samples lie farther apart, by 1/cos(slope) across "
       f"the axis (the side slopes up to {slope:.0f} degrees here: "
       f"{1 / math.cos(math.radians(slope)):.2f} times), and the sag grows with that arc step "
       "squared; along the axis nothing sags at all"),
      (leading, ": that is c^2/8R of the chords' lengths, the sag's leading order, "
       f"{100 * (1 - leading / sags.max()):.2g}% under the sag itself at this step; measure it: "
       "how far the chord's middle lies from the side"),
      (float((radius_m - np.sqrt(radius_m**2 - chord**2 / 4)).max()),
       ": that is each whole chord's sagitta on a circle of radius R; only the chord's part "
       "across the axis curves round the side (along the axis the side is straight: a chord "
       "there lies on it)"),
      (chord.max()**2 / (2 * radius_m),
       ": that is h^2/2R, how far a circle drops below its tangent a distance h away; a chord's "
       "sag, halfway between its ends, is about h^2/8R"),
      (float(sags.mean()), ": that is the chords' mean sag; the worst is the largest"),
      (float(other_sags.max()),
       f": that is how far the chords' middles lie from a cylinder along {other}; this one lies "
       f"along {axis}: measure each middle's distance from the axis across it, leaving its {axis} "
       "offset out"),
      (float(np.abs(cylinder.signed_distance(points)).max()),
       ": those are the samples' own distances from the side (they are on it); the sag is the "
       "chords' between them: how far each chord's middle lies from the side"),
  )
  return next((hint for value, hint in hints if _sag_matches(got, value)), "")


def _across_the_band(got, centre, radius_m, axis, layout_points):
  """The worst sag `got` of a stroke across the band against `chord_sag_m` of both steps at its
  worst chord, in words."""
  points = surfaces.Cylinder(centre, axis, radius_m).project(layout_points)
  worst = int(np.argmax(chord_sags_m(points, centre, radius_m, axis)))
  across = "xy".index(_OTHER_AXIS[axis])
  angles = np.arcsin((points[worst:worst + 2, across] - centre[across]) / radius_m)
  arc_m = radius_m * abs(angles[1] - angles[0])
  layout_m = float(np.linalg.norm(layout_points[worst + 1] - layout_points[worst]))
  return (f"Across the {100 * radius_m:g} cm bottle at a {1e3 * layout_m:.2f} mm layout step it "
          f"is {got * 1e6:.1f} um, at the band's edge: chord_sag_m of the arc step there "
          f"({1e3 * arc_m:.2f} mm) is {surfaces.chord_sag_m(arc_m, 1 / radius_m) * 1e6:.1f} um, "
          f"of the layout step {surfaces.chord_sag_m(layout_m, 1 / radius_m) * 1e6:.1f} um")


def check_chord_sag(worst_sag):
  """Checks a student's worst sag of the chords between samples projected onto a cylinder.

  Args:
    worst_sag: function (points, centre, radius_m, axis) -> the largest
      distance, metres (at least 0), between the side of the cylinder of
      radius `radius_m` along `axis` ("x" or "y") through `centre` and the
      straight chords that join consecutive `points` ((N, 3), on the side,
      in writing order).

  Returns:
    A `Verdict`.
  """
  def check():
    cases, sags = list(_sag_cases()), []
    for what, centre, radius_m, axis, layout_points in cases:
      points = surfaces.Cylinder(centre, axis, radius_m).project(layout_points)
      expected = reference_worst_sag_m(points, centre, radius_m, axis)
      got = float(checking.as_array(checking.call(worst_sag, points.copy(), centre, radius_m,
                                                  axis), (), "your worst sag"))
      if not _sag_matches(got, expected):
        raise checking.Failed(
            f"for {what}, your worst sag is {_um(got)}, expected {_um(expected)}"
            + _sag_hint(got, points, centre, radius_m, axis))
      sags.append(got)
    return (f"your worst sag matches the chords' middles on {len(cases)} strokes, within 0.1 nm. "
            + _across_the_band(sags[0], *cases[0][1:]))
  return checking.run("chord sag", check)
