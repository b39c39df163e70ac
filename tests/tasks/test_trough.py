"""Text inside a trough lying on the desk (surface="cylinder", convex=False): the inside of a
cylinder, written from above on its far wall."""


import numpy as np
import pytest

import robowriter_dmc
from robowriter_dmc.entities import pen as pen_lib
from robowriter_dmc.entities import trough
from robowriter_dmc.planning import surfaces
from robowriter_dmc.rendering import render
from robowriter_dmc.tasks import ink as ink_lib
from tests import written

_TEXT = "Hi 42"


def _written(controller="builtin", pen="vertical", axis="x"):
  """One episode inside the default trough, and its figures."""
  return written.episode(controller, pen, surface="cylinder", convex=False, text=_TEXT,
                         axis=axis)


@pytest.mark.parametrize("controller, pen, axis", [("builtin", "vertical", "x"),
                                                   ("external", "vertical", "x"),
                                                   ("builtin", "contact", "x"),
                                                   ("builtin", "vertical", "y")])
def test_the_ink_follows_the_plan_inside_the_trough_and_every_check_passes(controller, pen,
                                                                          axis):
  env, run, figures = _written(controller, pen, axis)
  written.assert_written_as_text(env, run, figures)
  surface = env.task.surface
  assert isinstance(surface, surfaces.Cylinder) and not surface.convex
  ink = np.concatenate(env.task.ink_polylines())
  assert np.abs(surface.signed_distance(ink)).max() <= ink_lib.CONTACT_M
  # On the far wall, under the axis: the inside's bottom, not its (open) top.
  assert np.all(ink[:, 2] < surface.centre[2] - 0.5 * surface.radius_m)


def test_the_builtin_policy_writes_what_the_builtin_mode_writes():
  builtin, external = _written()[0], _written("external")[0]
  np.testing.assert_array_equal(external.task.tip_record()["tip"],
                                builtin.task.tip_record()["tip"])


def test_the_band_ends_where_the_pens_barrel_would_reach_the_wall():
  env = _written()[0]
  surface, steepest = env.task.surface, trough.steepest_clear_deg(0.04)
  assert 40 < steepest < surfaces.MAX_STEEPNESS_DEG  # the barrel, not the projection, limits it
  slopes = np.degrees(surface.steepness_rad(np.concatenate(env.task.plan_polylines())))
  assert slopes.max() <= steepest
  # Just past the limit the barrel, 1 cm up the pen, is within a millimetre of the wall.
  barrel_m, from_tip_m = pen_lib.barrel_clearance()
  theta = np.radians(steepest + 0.5)
  wall = np.sqrt(0.04**2 - (0.04 * np.cos(theta) - from_tip_m)**2)
  assert 0.04 * np.sin(theta) + barrel_m > wall - 0.001
  # A wider trough lets the pen steeper; none past the projection's limit.
  assert steepest < trough.steepest_clear_deg(0.1) <= surfaces.MAX_STEEPNESS_DEG
  with pytest.raises(ValueError, match="too narrow for the pen's barrel"):
    trough.steepest_clear_deg(0.005)


def test_its_wall_is_closed_and_its_tiles_lie_within_it():
  surface = trough.resting_on(0.1, (0.0, 0.35), 0.04, "x", None)
  assert surface.centre[2] == pytest.approx(0.1 + 0.04 + trough.WALL_M)  # resting on the desk
  wall = trough.wall_mesh(surface, 0.14, 0.041)
  assert wall.is_watertight and wall.is_winding_consistent and wall.volume > 0
  assert wall.bounds[0, 2] == pytest.approx(0.1) and wall.bounds[1, 2] == pytest.approx(
      surface.centre[2])  # the lower half: open on top
  corners = trough.wall_tiles(surface, 0.14).reshape(-1, 3)
  radial = np.linalg.norm(corners[:, 1:] - surface.centre[1:], axis=1)
  assert radial.min() >= 0.04 and radial.max() <= 0.04 + trough.WALL_M + 1e-12
  assert corners[:, 2].max() <= surface.centre[2] + 1e-12


@pytest.mark.parametrize("kwargs, words", [
    (dict(axis="z"), "standing mug's inside"),
    (dict(text="Hello World", height=0.03), "too"),
    (dict(surface_offset=(0, 0, 0, 0.1)), "keeps its axis"),
])
def test_bad_options_are_a_value_error_before_anything_runs(kwargs, words):
  with pytest.raises(ValueError, match=words):
    robowriter_dmc.load("plane_text", task_kwargs=dict(
        dict(surface="cylinder", convex=False, text="Hi"), **kwargs))


def test_a_trough_stands_where_it_is_told():
  env = robowriter_dmc.load("plane_text", task_kwargs=dict(
      surface="cylinder", convex=False, text="Hi", position=(0.05, 0.4, 0.1)))
  assert env.task.surface.centre == pytest.approx((0.05, 0.4, 0.1 + 0.04 + trough.WALL_M))


def test_the_troughs_own_camera_shows_the_ink_inside():
  written = _written()[0]
  fresh = robowriter_dmc.load("plane_text", task_kwargs=dict(surface="cylinder", convex=False,
                                                             text=_TEXT))
  fresh.reset()
  before, after = (render.render_task(env, "trough/close_up", 160, 120)
                   for env in (fresh, written))
  inked = (before.mean(axis=2) > 200) & (after.mean(axis=2) < 120)
  assert inked.sum() > 30, inked.sum()
