"""Text on a bottle lying on the desk (surface="cylinder"): written on its label as on a sheet."""

import functools

import numpy as np
import pytest

import robowriter_dmc
from robowriter_dmc import runner
from robowriter_dmc.control import policies
from robowriter_dmc.grading import checks
from robowriter_dmc.grading import report
from robowriter_dmc.planning import episode
from robowriter_dmc.planning import surfaces
from robowriter_dmc.rendering import render
from robowriter_dmc.robots import ur5e
from robowriter_dmc.tasks import ink as ink_lib

_TEXT = "Hi 42"


@functools.lru_cache(maxsize=None)
def _written(controller="builtin", pen="vertical", axis="x"):
  """One episode on the default bottle, and its figures."""
  pen_kwargs = dict(contact=True) if pen == "contact" else dict(pen=pen)
  env = robowriter_dmc.load("plane_text", task_kwargs=dict(
      surface="cylinder", text=_TEXT, controller=controller, axis=axis, **pen_kwargs))
  run = runner.run_episode(env, policies.builtin(env) if controller == "external" else None)
  return env, run, report.evaluate(env.task, wall_time_s=run.wall_s)


@pytest.mark.parametrize("controller, pen, axis", [("builtin", "vertical", "x"),
                                                   ("external", "vertical", "x"),
                                                   ("builtin", "normal", "y"),
                                                   ("builtin", "normal", "x"),
                                                   ("builtin", "brush", "x"),
                                                   ("builtin", "contact", "x"),
                                                   ("builtin", "vertical", "z"),
                                                   ("external", "vertical", "z"),
                                                   ("builtin", "normal", "z")])
def test_the_ink_follows_the_plan_on_the_label_and_every_check_passes(controller, pen, axis):
  env, run, figures = _written(controller, pen, axis)
  assert run.terminated and run.fault is None
  grade = checks.check_episode(env.task, "plane_text", run.terminated, figures=figures)
  assert all(c.passed for c in grade), [c for c in grade if not c.passed]
  # Text's bounds; the pen along the normal follows it turning at 1/R, 25 rad/m (0.1-0.2 mm).
  assert figures.pen_down_line_error_rms_mm < 0.3 and figures.pen_down_line_error_max_mm < 1.0
  if pen == "vertical":
    assert figures.pen_down_line_error_rms_mm < 0.05
  assert figures.pen_down_surface_error_max_mm < 0.5 and figures.ink_coverage >= 0.99
  # The ink lies on the bottle's side, on its label, and curves round it.
  surface = env.task.surface
  assert isinstance(surface, surfaces.Cylinder) and surface.axis == axis
  ink = np.concatenate(env.task.ink_polylines())
  distance = np.abs(surface.signed_distance(ink))
  assert distance.max() <= ink_lib.CONTACT_M and np.median(distance) < 2e-4
  on_label = env.task.on_layout(ink)  # seen from above, or level from the arm on a mug
  x_min, y_min, x_max, y_max = env.task.sheet_bounds
  assert ((on_label[:, 0] >= x_min) & (on_label[:, 0] <= x_max) & (on_label[:, 1] >= y_min)
          & (on_label[:, 1] <= y_max)).all()
  depth = surface.projection.to_layout(ink)[:, 2]  # along the projection
  assert np.ptp(depth) > 2e-3  # it does curve: the text spans the label's band
  record = env.task.tip_record()
  inking = record["pen_down"].astype(bool) & (record["ink_width"] > 0)
  if pen == "vertical":  # along the projection: down on a bottle, level into a mug
    np.testing.assert_allclose(record["pen_axis"][inking], np.broadcast_to(
        surface.projection.d, (inking.sum(), 3)), atol=0.02)
  if pen in ("normal", "brush"):  # the pen along the normal while it writes
    normals = surface.normal(record["tip"][inking])
    cosine = -(record["pen_axis"][inking] * normals).sum(axis=1)
    assert np.degrees(np.arccos(np.clip(cosine, -1, 1))).max() < 2.0


def test_a_pen_along_the_normal_writes_a_band_the_arm_can_lean_to():
  vertical, normal = _written()[0].task, _written(pen="normal")[0].task
  steepest = {}
  for task in (vertical, normal):
    normals = task.surface.normal(np.concatenate(task.plan_polylines()))
    steepest[task] = np.degrees(np.arccos(normals[:, 2])).max()
  assert 25 < steepest[normal] <= ur5e.MAX_PEN_TILT_DEG < steepest[vertical] <= 60
  # What does not fit the narrower band is refused before anything runs.
  with pytest.raises(ValueError, match="too"):
    robowriter_dmc.load("plane_text", task_kwargs=dict(surface="cylinder", text=_TEXT,
                                                       pen="normal", height=0.04))
  robowriter_dmc.load("plane_text", task_kwargs=dict(surface="cylinder", text=_TEXT, height=0.04))


def test_round_bowls_on_the_mug_with_the_pen_along_the_normal_keep_the_joints_in_their_limit():
  # Round a standing mug the pen along the normal turns with it (25 rad/m) and the flange
  # swings 16 cm out, so going round costs the wrist ten times what going up does, and the
  # cost turns with every bowl: "eco" drove wrist 2 to 3.4 rad/s, over the UR5e's pi, when
  # the joint-speed cap was interpolated between the arm's samples and then smoothed over.
  env = robowriter_dmc.load("plane_text", task_kwargs=dict(surface="cylinder", axis="z",
                                                           text="eco", pen="normal"))
  run = runner.run_episode(env)
  figures = report.evaluate(env.task, wall_time_s=run.wall_s)
  assert run.terminated and run.fault is None
  grade = checks.check_episode(env.task, "plane_text", run.terminated, figures=figures)
  assert all(c.passed for c in grade), [c for c in grade if not c.passed]
  # Text's bounds, as on the bottle with this pen.
  assert figures.pen_down_line_error_rms_mm < 0.3 and figures.pen_down_line_error_max_mm < 1.0
  assert figures.pen_down_surface_error_max_mm < 0.5 and figures.ink_coverage >= 0.99
  # Along the strokes the joints keep near the planned 0.75 pi, and along the hops between them
  # near the planned 0.9 pi (as the approach and the return do): the tracking adds a little.
  record = env.task.tip_record()
  moves = env.task.plan.moves
  down = np.array([getattr(m, "pen_down", False) for m in moves])[record["move"].astype(int)]
  hopping = ~down & (record["move"] > 0) & (record["move"] < len(moves) - 1)
  assert np.abs(record["joint_vel"][down]).max() < 1.1 * episode.JOINT_SPEED_LIMIT_RADPS
  assert np.abs(record["joint_vel"][hopping]).max() < 1.02 * episode.JOINT_MOVE_SPEED_RADPS


def test_the_level_sprung_nib_holds_its_force_round_the_mug():
  # Toward the label's sides the level pen meets the mug at up to 49 degrees to its normal: the
  # nib's spring carries cos(49) of the normal force, and the contact's force alternated 0 and
  # 3 N at the control step's rate on the comma's and the "!"'s dots there (0.66 N RMS error)
  # while the force controller took the normal force as the pen's and acted at that rate.
  env = robowriter_dmc.load("plane_text", task_kwargs=dict(
      surface="cylinder", axis="z", contact=True, text="Hello World, UR5e!", wrap=True))
  run = runner.run_episode(env)
  figures = report.evaluate(env.task, wall_time_s=run.wall_s)
  assert run.terminated and run.fault is None
  grade = checks.check_episode(env.task, "plane_text", run.terminated, figures=figures)
  assert all(c.passed for c in grade), [c for c in grade if not c.passed]
  assert figures.pen_down_pen_force_rms_error_n < 0.05  # 0.015 N
  assert 0.8 < figures.pen_down_pen_force_min_n <= figures.pen_down_pen_force_max_n < 1.3
  assert figures.pen_down_line_error_rms_mm < 0.3 and figures.ink_coverage >= 0.95


def test_the_builtin_policy_writes_what_the_builtin_mode_writes():
  builtin, external = _written()[0], _written("external")[0]
  np.testing.assert_array_equal(external.task.tip_record()["tip"],
                                builtin.task.tip_record()["tip"])


def test_the_text_fits_the_label_and_the_options_have_a_bottles_defaults():
  env = _written()[0]
  settings = env.task.settings
  assert (settings.surface, settings.radius_m, settings.convex, settings.axis,
          settings.length_m) == ("cylinder", 0.04, True, "x", None)
  assert env.task.surface.length_m == 0.2  # the bottle's label; a mug's is 0.1
  # The band the pen can write in: 60 degrees either side of the top, less the margin.
  area = env.task.area
  assert area.y_max_m - area.y_min_m == pytest.approx(2 * 0.04 * np.sin(np.radians(60)))
  low, high = env.task.layout.boxes[0].low, env.task.layout.boxes[-1].high
  assert low[1] >= area.y_min_m and high[1] <= area.y_max_m
  # The sphere's defaults are as they were.
  sphere = robowriter_dmc.load("sphere_text", task_kwargs=dict(text="Hi")).task.settings
  assert (sphere.surface, sphere.radius_m, sphere.convex, sphere.axis) == ("sphere", 1.3, False,
                                                                           None)


@pytest.mark.parametrize("kwargs, words", [
    (dict(surface="cylinder", radius=1.3), "cylinder's radius"),
    (dict(surface="cylinder", radius=0.01), "radius"),
    (dict(axis="y"), "axis is an option of the cylinder surface"),
    (dict(surface="sphere", length=0.1), "length is an option of the cylinder surface"),
    (dict(length=0.1), "surface='cylinder'"),
    (dict(convex=True), "pass surface='cylinder'"),
    (dict(surface="cylinder", axis="z", convex=False), "standing mug's inside"),
    (dict(surface="cylinder", locate="camera"), "locate='camera' finds the desk's sheet"),
    (dict(surface="cylinder", text="Hello World", height=0.03), "too"),
    (dict(surface="cylinder", surface_offset=(0, 0, 0, 0.1)), "keeps its axis"),
    (dict(surface="cylinder", surface_offset=(0, 0, 0, 0, 0.01)), "radius"),
    (dict(surface="torus"), "surface"),
    (dict(surface="cylinder", axis="z", contact=True, pen="normal"), "standing mug"),
    (dict(surface="cylinder", axis="z", length=0.2), "at most 0.12 m"),
    (dict(surface="cylinder", axis="z", text="Hello World, UR5e!"), "wrap=True"),
    (dict(surface="cylinder", position=(0.0, 0.35)), "three numbers"),
    (dict(surface="cylinder", project_along=(1, 0, -1)), "across the cylinder's axis"),
    (dict(surface="cylinder", project_along=(1, 0, 0)), "never meets its side"),
    (dict(surface="cylinder", project_along=(0, 0, 1)), "points up"),
    (dict(surface="cylinder", position=(3.0, 0.0, 0.1)), "reach"),
])
def test_bad_options_are_a_value_error_before_anything_runs(kwargs, words):
  with pytest.raises(ValueError, match=words):
    robowriter_dmc.load("plane_text", task_kwargs=dict(dict(text="Hi"), **kwargs))


def test_text_projected_at_a_slant_lands_along_its_rays():
  # From the arm's side, 27 degrees off the vertical: the pen comes in along the projection.
  env = robowriter_dmc.load("plane_text", task_kwargs=dict(surface="cylinder", text=_TEXT,
                                                           project_along=(0.0, 0.5, -1.0)))
  run = runner.run_episode(env)
  figures = report.evaluate(env.task, wall_time_s=run.wall_s)
  grade = checks.check_episode(env.task, "plane_text", run.terminated, figures=figures)
  assert run.fault is None and all(c.passed for c in grade), [c for c in grade if not c.passed]
  assert figures.pen_down_line_error_rms_mm < 0.05
  surface = env.task.surface
  np.testing.assert_allclose(surface.projection.d, np.array([0.0, 0.5, -1.0]) / np.sqrt(1.25))
  record = env.task.tip_record()
  inking = record["pen_down"].astype(bool) & (record["ink_width"] > 0)
  np.testing.assert_allclose(record["pen_axis"][inking],
                             np.broadcast_to(surface.projection.d, (inking.sum(), 3)), atol=0.02)
  # The ink is on the side where it faces the slanted pen within the limit, and it leans with
  # it: centred on the arm's side of the top.
  ink = np.concatenate(env.task.ink_polylines())
  assert np.abs(surface.signed_distance(ink)).max() <= ink_lib.CONTACT_M
  assert np.degrees(surface.steepness_rad(ink)).max() <= surfaces.MAX_STEEPNESS_DEG + 0.5
  assert np.median(ink[:, 1]) < surface.centre[1] - 0.01


def test_a_bottle_and_a_mug_stand_where_they_are_told():
  lying, standing = (robowriter_dmc.load("plane_text", task_kwargs=dict(
      surface="cylinder", text="Hi", axis=axis, position=at)).task.surface
      for axis, at in (("x", (0.05, 0.4, 0.12)), ("z", (0.05, 0.52, 0.1))))
  assert lying.centre == pytest.approx((0.05, 0.4, 0.12 + 0.04))  # its axis over the point
  assert standing.centre == pytest.approx((0.05, 0.52, 0.1 + 0.05 + 0.05))  # the label 5 cm up


def test_the_bottles_own_camera_shows_the_ink_on_its_label():
  written = _written()[0]
  fresh = robowriter_dmc.load("plane_text", task_kwargs=dict(surface="cylinder", text=_TEXT))
  fresh.reset()
  before, after = (render.render_task(env, "bottle/close_up", 160, 120) for env in (fresh, written))
  # The ink is dark on the white label: pixels that were light and now are dark.
  inked = (before.mean(axis=2) > 200) & (after.mean(axis=2) < 120)
  assert inked.sum() > 30, inked.sum()
