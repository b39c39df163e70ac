"""The exercises' checkers: right answers pass, and each kind of wrong answer is named."""

import numpy as np
import pytest

from robowriter_dmc import exercises
from robowriter_dmc.exercises import checking
from robowriter_dmc.exercises import cylinder as cylinder_exercise
from robowriter_dmc.exercises import dls
from robowriter_dmc.exercises import force as force_exercise
from robowriter_dmc.planning import surfaces


def _not_yet(*_):
  raise NotImplementedError


# -- minimum jerk --------------------------------------------------------------

def _u(tau):
  return 10 * tau**3 - 15 * tau**4 + 6 * tau**5


def _du(tau):
  return 30 * tau**2 - 60 * tau**3 + 30 * tau**4


def _ddu(tau):
  return 60 * tau - 180 * tau**2 + 120 * tau**3


def test_the_minjerk_scaling_and_its_derivatives_pass():
  verdict = exercises.check_minjerk(_u, _du, _ddu)
  assert verdict and verdict.passed, verdict
  assert "u, du/dtau, d2u/dtau2 match" in str(verdict)


@pytest.mark.parametrize("wrong, says", [
    (lambda tau: tau, "at tau = 0.25 your u is 0.25, expected 0.1035"),  # linear timing
    (lambda tau: 10 * tau**3 - 15 * tau**4 + 6 * tau**5 + 0.01, "at tau = 0 your u is 0.01"),
    (lambda tau: 10 * tau**3 - 15 * tau**4 + 5 * tau**5, "at tau = 1 your u is 0, expected 1"),
])
def test_a_wrong_scaling_is_told_where_it_is_wrong(wrong, says):
  verdict = exercises.check_minjerk(wrong)
  assert not verdict
  assert says in verdict.message, verdict.message


def test_a_smoothstep_right_at_0_half_and_1_is_caught_where_it_differs():
  verdict = exercises.check_minjerk(lambda tau: 3 * tau**2 - 2 * tau**3)
  assert not verdict and verdict.message.startswith("at tau = 0.25 your u is 0.1562")


def test_a_wrong_derivative_at_the_ends_gets_the_rest_hint():
  verdict = exercises.check_minjerk(_u, lambda tau: 30 * tau**2 - 60 * tau**3 + 30 * tau**4 + 1)
  assert not verdict and "at tau = 0 your du/dtau is 1" in verdict.message
  assert "starts and ends at rest" in verdict.message


def test_an_unfilled_function_is_not_implemented_yet():
  verdict = exercises.check_minjerk(_not_yet)
  assert not verdict and verdict.message == checking.NOT_IMPLEMENTED
  assert str(verdict).startswith("NOT YET minimum-jerk scaling: not implemented yet")


@pytest.mark.parametrize("broken, says", [
    (lambda tau: 1 / 0, "your function raised ZeroDivisionError: division by zero, when called "
                        "with 0"),
    (lambda tau: [tau, tau], "your u has shape (2,), expected ()"),
    (lambda tau: float("nan"), "your u has NaN or infinite values"),
    (lambda tau: "half", "your u should be numbers, got 'half'"),
    (lambda tau: None, "your function returned None where your u should be: does it `return`"),
])
def test_a_function_that_breaks_is_told_how_not_a_traceback(broken, says):
  verdict = exercises.check_minjerk(broken)
  assert not verdict and says in verdict.message, verdict.message


def _duration(distance, speed, accel):
  return max(15 / 8 * distance / speed, np.sqrt(10 * np.sqrt(3) / 3 * distance / accel))


def test_the_minjerk_duration_passes():
  assert exercises.check_minjerk_duration(_duration)


@pytest.mark.parametrize("wrong, says", [
    (lambda d, v, a: 15 / 8 * d / v, "keeps the speed limit only"),
    (lambda d, v, a: np.sqrt(10 * np.sqrt(3) / 3 * d / a), "keeps the acceleration limit only"),
    (lambda d, v, a: d / v, "for 0.02 m at up to 0.05 m/s and 0.5 m/s^2 your T is 0.4 s"),
])
def test_a_wrong_duration_is_told_which_limit_it_forgot(wrong, says):
  verdict = exercises.check_minjerk_duration(wrong)
  assert not verdict and says in verdict.message, verdict.message


# -- sphere projection -----------------------------------------------------------

def _project(x, y, centre, radius_m, convex):
  side = 1.0 if convex else -1.0
  return centre[2] + side * np.sqrt(radius_m**2 - (x - centre[0])**2 - (y - centre[1])**2)


def test_the_projection_passes_on_both_sides():
  verdict = exercises.check_sphere_projection(_project)
  assert verdict, verdict
  assert "inside and outside" in verdict.message


def test_writing_on_the_wrong_side_is_named():
  verdict = exercises.check_sphere_projection(
      lambda x, y, centre, radius_m, convex: _project(x, y, centre, radius_m, not convex))
  assert not verdict and "that is the other side of the sphere" in verdict.message
  assert "inside (concave)" in verdict.message


def test_a_projection_about_the_origin_is_wrong_where_the_centre_is_not():
  verdict = exercises.check_sphere_projection(
      lambda x, y, centre, radius_m, convex: _project(x, y, (0.0, 0.0, centre[2]), radius_m,
                                                      convex))
  assert not verdict and "your z is" in verdict.message and "expected" in verdict.message


def test_an_unfilled_projection_is_not_implemented_yet():
  assert exercises.check_sphere_projection(_not_yet).message == checking.NOT_IMPLEMENTED


# -- the bottle: projection and the chord's sag ----------------------------------------

def _onto_cylinder(x, y, centre, radius_m, axis, convex):
  cx, cy, cz = centre
  across = y - cy if axis == "x" else x - cx
  side = 1.0 if convex else -1.0
  return np.array([x, y, cz + side * np.sqrt(radius_m**2 - across**2)])


def _other_axis(axis):
  return "y" if axis == "x" else "x"


def test_the_cylinder_projection_passes_on_both_axes_and_both_sides():
  verdict = exercises.check_cylinder_projection(_onto_cylinder)
  assert verdict, verdict
  assert "bottles along x and y, outside and inside" in verdict.message


@pytest.mark.parametrize("wrong, says", [
    (lambda x, y, c, r, a, convex: _onto_cylinder(x, y, c, r, a, not convex),
     "that is the other side of the cylinder"),
    (lambda x, y, c, r, a, convex: _onto_cylinder(x, y, c, r, _other_axis(a), convex),
     "that is a cylinder along y. Along its axis (x) a cylinder does not curve"),
    (lambda x, y, c, r, a, convex: np.array([x, y, c[2] + (1 if convex else -1) * np.sqrt(
        r**2 - (x - c[0])**2 - (y - c[1])**2)]), "that is the sphere's formula"),
    (lambda x, y, c, r, a, convex: _onto_cylinder(x, y, c, r, a, convex)[2],
     "your function returned one number, 0.257: return the point on the side itself"),
    (lambda x, y, c, r, a, convex: _onto_cylinder(x, y, c, r, a, convex) - [0, 0.001, 0],
     "straight down keeps the layout point's own x and y"),
    (lambda x, y, c, r, a, convex: _onto_cylinder(x, y, (0.0, 0.0, c[2]), r, a, convex),
     "a square root of a negative number?"),  # the offset from the origin, not the axis
    (lambda x, y, c, r, a, convex: _onto_cylinder(x, y, c, 2 * r, a, convex),
     "your point is [-0.01665, 0.3645, 0.3576], expected [-0.01665, 0.3645, 0.257]"),
])
def test_a_wrong_cylinder_projection_is_told_what_it_did(wrong, says):
  with np.errstate(invalid="ignore"):
    verdict = exercises.check_cylinder_projection(wrong)
  assert not verdict and says in verdict.message, verdict.message
  assert "on the outside (convex) of a cylinder of radius 0.1 m along x" in verdict.message


def test_the_inside_and_bottles_along_y_are_tried_too():
  # Right on the outside along x and y, wrong inside: the checker gets there.
  verdict = exercises.check_cylinder_projection(
      lambda x, y, c, r, a, convex: _onto_cylinder(x, y, c, r, a, True))
  assert not verdict and "on the inside (concave)" in verdict.message
  assert "that is the other side of the cylinder" in verdict.message
  verdict = exercises.check_cylinder_projection(
      lambda x, y, c, r, a, convex: _onto_cylinder(x, y, c, r, "x", convex))
  assert not verdict and "along y" in verdict.message and "that is a cylinder along x" in (
      verdict.message)


def test_an_unfilled_cylinder_projection_is_not_implemented_yet():
  assert exercises.check_cylinder_projection(_not_yet).message == checking.NOT_IMPLEMENTED


def _from_axis(points, centre, axis):
  """How far (N, 3) points lie from the axis, across it, m."""
  offsets = points - np.asarray(centre)
  offsets[:, "xyz".index(axis)] = 0.0
  return np.linalg.norm(offsets, axis=1)


def _middles(points, centre, axis):
  """How far the chords' middles lie from the axis, m."""
  return _from_axis((points[1:] + points[:-1]) / 2, centre, axis)


def _worst_sag(points, centre, radius_m, axis):
  return float(np.abs(radius_m - _middles(points, centre, axis)).max())


def _steps(points):
  return np.linalg.norm(np.diff(points, axis=0), axis=1)


def test_the_worst_sag_passes_and_is_set_beside_chord_sag_m():
  verdict = exercises.check_chord_sag(_worst_sag)
  assert verdict, verdict
  # At the band's edge (60 degrees) the arc step is twice the layout step, the sag 4 times.
  assert ("at a 1.98 mm layout step it is 42.1 um, at the band's edge: chord_sag_m of the arc "
          "step there (3.67 mm) is 42.1 um, of the layout step 12.2 um") in verdict.message


@pytest.mark.parametrize("wrong, says", [
    (lambda p, c, r, a: -_worst_sag(p, c, r, a), "your sag is negative"),
    (lambda p, c, r, a: float(np.linalg.norm(np.diff(p, axis=0)[:, :2], axis=1).max()**2 /
                              (8 * r)),
     "that is h^2/8R with h = 1.98 mm, the step seen from above (the layout step)"),
    (lambda p, c, r, a: float(_steps(p).max()**2 / (8 * r)),
     "that is c^2/8R of the chords' lengths, the sag's leading order, 0.053% under"),
    (lambda p, c, r, a: float(_steps(p).max()**2 / (2 * r)), "that is h^2/2R"),
    (lambda p, c, r, a: float((r - np.sqrt(r**2 - _steps(p)**2 / 4)).max()),
     "for a stroke along the axis of a 4 cm bottle along x, 20 mm off its top, every 2 mm, your "
     "worst sag is 12.5 um, expected 0 um: that is each whole chord's sagitta"),
    (lambda p, c, r, a: float(np.abs(r - _middles(p, c, a)).mean()),
     "that is the chords' mean sag"),
    (lambda p, c, r, a: _worst_sag(p, c, r, _other_axis(a)),
     "that is how far the chords' middles lie from a cylinder along y"),
    (lambda p, c, r, a: float(np.abs(r - _from_axis(p, c, a)).max()),
     "those are the samples' own distances from the side"),
    (lambda p, c, r, a: float(np.abs(r - _middles(p, c, a))[0]),
     "for a stroke across a 2 cm bottle along y, from its top to 60 degrees down its side, every "
     "5 mm, your worst sag is 118.9 um, expected 288.7 um"),  # the first chord only
    (lambda p, c, r, a: [_worst_sag(p, c, r, a)] * 2, "your worst sag has shape (2,)"),
])
def test_a_wrong_worst_sag_is_told_what_it_computed(wrong, says):
  verdict = exercises.check_chord_sag(wrong)
  assert not verdict and says in verdict.message, verdict.message


def test_the_reference_sag_is_chord_sag_m_of_the_arc_step_not_the_layout_step():
  bottle = surfaces.Cylinder((0.0, 0.35, 0.14), "x", 0.04)
  for slope_deg in (0.0, 30.0, 55.0):
    # A 1 mm layout step across the axis, centred `slope_deg` down the side.
    y = 0.35 + 0.04 * np.sin(np.radians(slope_deg)) + np.array([-0.0005, 0.0005])
    points = bottle.project(np.column_stack([[0.0, 0.0], y]))
    arc_m = 0.04 * abs(np.diff(np.arcsin((points[:, 1] - 0.35) / 0.04)))[0]
    sag_m = cylinder_exercise.reference_worst_sag_m(points, bottle.centre, 0.04, "x")
    assert sag_m == pytest.approx(_worst_sag(points, bottle.centre, 0.04, "x"), abs=1e-15)
    assert sag_m == pytest.approx(surfaces.chord_sag_m(arc_m, 25.0), rel=0.01)
    # The layout step's h^2/8R is right at the top only: 1/cos^2 under it down the side.
    flat_m = surfaces.chord_sag_m(0.001, 25.0)
    assert sag_m / flat_m == pytest.approx(1 / np.cos(np.radians(slope_deg))**2, rel=0.01)


def test_the_worst_sag_may_change_the_points_it_was_given():
  def mutating(points, centre, radius_m, axis):
    sag = _worst_sag(points, centre, radius_m, axis)
    points[:] = 0  # a student's in-place mistake must not change the reference or its hints
    return sag
  assert exercises.check_chord_sag(mutating)


def test_an_unfilled_worst_sag_is_not_implemented_yet():
  assert exercises.check_chord_sag(_not_yet).message == checking.NOT_IMPLEMENTED


# -- damped least squares ----------------------------------------------------------

def _dls(jacobian, error, damping):
  return jacobian.T @ np.linalg.solve(jacobian @ jacobian.T + damping**2 * np.eye(len(error)),
                                      error)


def test_the_dls_step_passes():
  verdict = exercises.check_dls_step(_dls)
  assert verdict, verdict


def test_the_reference_is_the_formula_the_message_names():
  rng = np.random.default_rng(5)
  jacobian, error = rng.normal(size=(3, 6)), rng.normal(size=3)
  np.testing.assert_allclose(dls.reference_step(jacobian, error, 0.1),
                             np.linalg.solve(jacobian.T @ jacobian + 0.01 * np.eye(6),
                                             jacobian.T @ error), atol=1e-12)


@pytest.mark.parametrize("wrong, says", [
    (lambda j, e, d: -_dls(j, e, d), "your step moves the tip away from the target"),
    (lambda j, e, d: np.linalg.pinv(j) @ e, "that is the plain pseudo-inverse"),
    (lambda j, e, d: j.T @ e, "that is the Jacobian transpose"),
    (lambda j, e, d: _dls(j, e, d)[:3], "has shape (3,), expected (6,)"),
    (lambda j, e, d: _dls(j, e, 2 * d), "your dq is"),
])
def test_a_wrong_step_is_told_what_it_did(wrong, says):
  verdict = exercises.check_dls_step(wrong)
  assert not verdict and says in verdict.message, verdict.message


def test_the_step_may_not_change_the_inputs_it_was_given():
  def mutating(jacobian, error, damping):
    dq = _dls(jacobian, error, damping)
    jacobian[:] = 0  # a student's in-place mistake must not change the reference
    return dq
  assert exercises.check_dls_step(mutating)


def test_an_unfilled_step_is_not_implemented_yet():
  assert exercises.check_dls_step(_not_yet).message == checking.NOT_IMPLEMENTED


# -- manipulability -----------------------------------------------------------------

def test_the_manipulability_passes():
  assert exercises.check_manipulability(lambda j: np.sqrt(np.linalg.det(j @ j.T)))


@pytest.mark.parametrize("wrong, says", [
    (lambda j: np.linalg.det(j @ j.T), "that is det(J J^T); the manipulability is its square root"),
    (lambda j: np.sqrt(abs(np.linalg.det(j.T @ j))), "det(J^T J) is 0 for every arm"),
    (lambda j: np.linalg.norm(j), "your manipulability is"),
])
def test_a_wrong_manipulability_is_told_what_it_computed(wrong, says):
  verdict = exercises.check_manipulability(wrong)
  assert not verdict and says in verdict.message, verdict.message


def test_an_unfilled_manipulability_is_not_implemented_yet():
  assert exercises.check_manipulability(_not_yet).message == checking.NOT_IMPLEMENTED


# -- a grid letter ------------------------------------------------------------------

def test_the_grid_fonts_own_strokes_pass():
  assert exercises.check_grid_letter("A", ["M 0 0 L 2 6 L 4 0", "M 0.67 2 L 3.33 2"])


@pytest.mark.parametrize("strokes, says", [
    (["M 0 0 L 2 6 L 4 0"], "your A has 1 strokes, the grid font's has 2"),
    (["M 4 0 L 2 6 L 0 0", "M 0.67 2 L 3.33 2"], "stroke 1 runs backwards"),
    (["M 0.67 2 L 3.33 2", "M 0 0 L 2 6 L 4 0"], "(strokes come in writing order)"),
    (["M 0 0 L 2 5 L 4 0", "M 0.67 2 L 3.33 2"], "stroke 1 goes from [0, 0] to [4, 0]"),
    ("M 0 0 L 2 6 L 4 0", "give a list of SVG path strings"),
    (["M 0 0 L a b", "M 0.67 2 L 3.33 2"], "does not parse"),
])
def test_a_wrong_letter_is_told_which_stroke_is_wrong(strokes, says):
  verdict = exercises.check_grid_letter("A", strokes)
  assert not verdict and says in verdict.message, verdict.message


def test_the_letter_may_come_from_a_function_and_an_unfilled_one_is_not_implemented_yet():
  assert exercises.check_grid_letter("A", lambda: ["M 0 0 L 2 6 L 4 0", "M 0.67 2 L 3.33 2"])
  assert exercises.check_grid_letter("A", _not_yet).message == checking.NOT_IMPLEMENTED
  assert "give a list" in exercises.check_grid_letter("A", lambda: None).message


def test_a_character_the_grid_font_lacks_is_said_so():
  verdict = exercises.check_grid_letter("\u00e9", ["M 0 0 L 1 1"])
  assert not verdict and "not in the grid font" in verdict.message


# -- the pen-up hop -----------------------------------------------------------------

def _hop(start, end, lift_m):
  up = start + [0.0, 0.0, lift_m]
  return [start, up, end + [0.0, 0.0, lift_m], end]


def test_a_lift_travel_descend_hop_passes():
  assert exercises.check_pen_hop(_hop)


@pytest.mark.parametrize("wrong, says", [
    (lambda s, e, h: [s, e], "moves across from waypoint 0 to 1 at 0.0 mm above the paper"),
    (lambda s, e, h: [s, s + [0, 0, h / 2], e + [0, 0, h / 2], e], "under the"),
    (lambda s, e, h: [s, (s + e) / 2 + [0, 0, h], e], "moves across from waypoint 0 to 1"),
    (lambda s, e, h: [s + [0, 0, h], e + [0, 0, h], e], "does not start where the stroke ended"),
    (lambda s, e, h: [s, s + [0, 0, h], e + [0, 0, h]], "does not end where the next stroke"),
    (lambda s, e, h: [s, s - [0, 0, 0.001], s + [0, 0, h], e + [0, 0, h], e], "into the paper"),
    (lambda s, e, h: None, "returned None"),
    (lambda s, e, h: 5, "should be a list of (x, y, z) waypoints, got 5"),
    (lambda s, e, h: [[0, 0], [1, 1]], "has shape (2, 2), expected (2, 3)"),
])
def test_a_wrong_hop_is_told_what_the_pen_would_do(wrong, says):
  verdict = exercises.check_pen_hop(lambda s, e, h: wrong(np.asarray(s), np.asarray(e), h))
  assert not verdict and says in verdict.message, verdict.message


def test_an_unfilled_hop_is_not_implemented_yet():
  assert exercises.check_pen_hop(_not_yet).message == checking.NOT_IMPLEMENTED


# -- the pen's admittance ------------------------------------------------------

def _admittance(e, force_n, setpoint_n, damping, step_s, bound):
  error = min(max(setpoint_n - force_n, -setpoint_n), setpoint_n)
  return min(max(e + error / damping * step_s, -bound), bound)


def test_the_admittance_step_passes():
  verdict = exercises.check_admittance_step(_admittance)
  assert verdict, verdict
  assert "(F* - F) / b" in verdict.message


def test_the_reference_is_the_task_controllers_own_step():
  # 0.4 N too light for 2 ms at b = 10: 0.08 mm deeper; a 9 N spike backs off at F*/b only.
  assert force_exercise.reference_step(0.0, 0.6, 1.0, 10.0, 0.002, 0.015) == pytest.approx(8e-5)
  assert force_exercise.reference_step(0.001, 9.0, 1.0, 10.0, 0.002, 0.015) == pytest.approx(8e-4)
  assert force_exercise.reference_step(0.0149, 0.1, 1.0, 10.0, 0.002, 0.015) == 0.015


@pytest.mark.parametrize("wrong, says", [
    (lambda e, f, s, b, dt, bound: e - (s - f) / b * dt, "the sign is turned round"),
    (lambda e, f, s, b, dt, bound: min(max(e + (s - f) / b * dt, -bound), bound),
     "clip the force error at +-F*"),
    (lambda e, f, s, b, dt, bound: e + min(max(s - f, -s), s) / b * dt,
     "keep the correction within +-bound"),
    (lambda e, f, s, b, dt, bound: e + (s - f) / b, "multiply it by the step dt"),
    (lambda e, f, s, b, dt, bound: None, "does it `return` it?"),
])
def test_a_wrong_admittance_is_told_what_it_did(wrong, says):
  verdict = exercises.check_admittance_step(wrong)
  assert not verdict
  assert says in verdict.message, verdict.message


def test_an_unfilled_admittance_is_not_implemented_yet():
  verdict = exercises.check_admittance_step(_not_yet)
  assert not verdict and verdict.message == checking.NOT_IMPLEMENTED


# -- the greedy stroke order -----------------------------------------------------

def _greedy(strokes, flip=True):
  order, left, pen = [(0, False)], set(range(1, len(strokes))), strokes[0][-1]
  while left:
    _, i, flipped = min((np.linalg.norm(strokes[i][-1 if f else 0] - pen), i, f)
                        for i in left for f in ((False, True) if flip else (False,)))
    order.append((i, flipped))
    left.discard(i)
    pen = strokes[i][0 if flipped else -1]
  return order


def test_the_greedy_order_passes_as_vpypes_linesort():
  verdict = exercises.check_greedy_order(_greedy)
  assert verdict.passed, verdict
  assert "your order is vpype's linesort on all 6 sets of strokes" in str(verdict)


@pytest.mark.parametrize("wrong, says", [
    (lambda strokes: [(i, False) for i in range(len(strokes))],
     "differs from vpype's at step 1: with the pen at"),  # the file's own order
    (lambda strokes: [(i, False) for i in range(len(strokes) - 1)],
     "should draw each of the 4 strokes once"),
    (lambda strokes: _greedy(strokes, flip=False), "vpype stroke 1 reversed"),  # never reversed
    (lambda strokes: _greedy(strokes)[::-1], "the first stroke is drawn first"),
    (lambda strokes: 7, "should be a list of (index, reversed) pairs"),
])
def test_each_wrong_order_is_named(wrong, says):
  verdict = exercises.check_greedy_order(wrong)
  assert not verdict.passed and says in verdict.message, verdict
  assert exercises.check_greedy_order(_not_yet).message == checking.NOT_IMPLEMENTED
