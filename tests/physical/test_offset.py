"""A surface that moved: the offset's geometry, and the tasks that write on a moved surface."""

import math

from hypothesis import given
from hypothesis import settings
from hypothesis import strategies as st
import numpy as np
import pytest

import robowriter_dmc
from robowriter_dmc import runner
from robowriter_dmc import surfaces
from robowriter_dmc.grading import report
from robowriter_dmc.physical import offset as offset_lib

_PIVOT = (0.0, 0.35)
_offsets = st.builds(offset_lib.SurfaceOffset, st.floats(-0.05, 0.05), st.floats(-0.05, 0.05),
                     st.floats(-0.02, 0.02), st.floats(-0.3, 0.3))
_xy = st.tuples(st.floats(-0.4, 0.4), st.floats(0.1, 0.6))


@settings(max_examples=60, deadline=None)
@given(_offsets, st.lists(_xy, min_size=1, max_size=5), st.booleans())
def test_the_moved_surface_holds_the_carried_points(offset, xy, convex):
  for surface in (surfaces.Plane(0.1), surfaces.Sphere.through((0, 0.35, 0.1), 1.3, convex)):
    points = surface.project(np.array(xy))
    carried = offset.apply(points, _PIVOT)
    moved = offset.moved(surface, _PIVOT)
    np.testing.assert_allclose(moved.signed_distance(carried), 0.0, atol=1e-9)
    np.testing.assert_allclose(offset.undo(carried, _PIVOT), points, atol=1e-12)
    # Rigid: distances between the points are kept.
    np.testing.assert_allclose(np.linalg.norm(carried - carried[:1], axis=1),
                               np.linalg.norm(points - points[:1], axis=1), atol=1e-12)


def test_yaw_turns_about_the_pivot_counter_clockwise():
  offset = offset_lib.SurfaceOffset(yaw_rad=math.pi / 2)
  np.testing.assert_allclose(offset.apply([[0.1, 0.35, 0.1]], _PIVOT), [[0.0, 0.45, 0.1]],
                             atol=1e-12)
  np.testing.assert_allclose(offset.apply([[0.0, 0.35, 0.2]], _PIVOT), [[0.0, 0.35, 0.2]])


def test_a_draw_stays_within_its_bounds_and_follows_the_seed():
  bounds = offset_lib.PLANE_JITTER
  draws = [offset_lib.SurfaceOffset.draw(np.random.RandomState(7), bounds) for _ in range(2)]
  assert draws[0] == draws[1]
  rng = np.random.RandomState(0)
  many = np.array([offset_lib.SurfaceOffset.draw(rng, bounds).as_tuple() for _ in range(500)])
  assert (np.abs(many) <= bounds).all()
  assert (np.abs(many).max(axis=0) > 0.9 * np.array(bounds)).all()  # and uses them


def _paper_centre(env):
  return env.physics.named.data.geom_xpos["table/paper"].copy()


def test_jitter_moves_the_sheet_each_episode_and_says_where():
  env = robowriter_dmc.load("plane_text", task_kwargs=dict(text="Hi", surface_jitter=True,
                                                           random=3))
  seen = []
  for _ in range(3):
    first = env.reset().observation
    offset = env.task.surface_offset
    np.testing.assert_allclose(first["surface_offset"], offset.as_tuple())
    carried = offset.apply(np.array([0.0, 0.35, 0.0995]), env.task.area.centre)
    np.testing.assert_allclose(_paper_centre(env), carried, atol=1e-9)
    assert env.task.actual_surface.height_m == pytest.approx(0.1 + offset.dz_m)
    seen.append(offset.as_tuple())
  assert len(set(seen)) == 3
  again = robowriter_dmc.load("plane_text", task_kwargs=dict(text="Hi", surface_jitter=True,
                                                             random=3))
  again.reset()
  assert again.task.surface_offset.as_tuple() == seen[0]


@pytest.mark.parametrize("task_name, offset, in_the_air", [
    ("plane_text", (0.0, 0.0, -0.003, 0.0), True),
    ("sphere_text", (0.0, 0.0, 0.002, 0.0), False),
])
def test_open_loop_on_a_moved_surface_says_how_far_off_it_wrote(task_name, offset, in_the_air):
  env = robowriter_dmc.load(task_name, task_kwargs=dict(text="Hi", surface_offset=offset))
  runner.run_episode(env)
  figures = report.evaluate(env.task)
  gap_mm = abs(offset[2]) * 1e3
  above, below = figures["pen_down_above_surface_max_mm"], figures["pen_down_below_surface_max_mm"]
  assert (above if in_the_air else below) == pytest.approx(gap_mm, abs=0.1)
  assert (below if in_the_air else above) < 0.1
  assert figures["ink_coverage"] < 0.2  # the kinematic pen does not find the surface
  assert figures["surface_offset"] == list(offset)


def test_a_turned_sheet_takes_ink_in_its_own_frame():
  yaw = math.radians(4)
  env = robowriter_dmc.load("plane_text", task_kwargs=dict(text="Hi",
                                                           surface_offset=(0, 0, 0, yaw)))
  runner.run_episode(env)
  # The plane has not moved in height, so the pen writes; the ink is the plan, unturned,
  # which on the turned sheet lies turned the other way.
  ink = np.concatenate(env.task.ink_polylines())
  on_sheet = env.task.to_sheet_frame(ink)
  expected = offset_lib.SurfaceOffset(yaw_rad=-yaw).apply(ink, env.task.area.centre)
  np.testing.assert_allclose(on_sheet, expected, atol=1e-12)
  assert report.evaluate(env.task)["ink_coverage"] < 0.5


@pytest.mark.parametrize("value, message", [
    ((0.0, 0.0, 0.0), "4 numbers"),
    ("0,0,0,0", "4 numbers"),
    ((0.5, 0.0, 0.0, 0.0), "dx"),
    ((0.0, 0.0, 0.0, float("nan")), "yaw"),
])
def test_bad_offsets_are_refused_before_anything_runs(value, message):
  with pytest.raises(ValueError, match=message):
    robowriter_dmc.load("plane_text", task_kwargs=dict(surface_offset=value))


def test_offset_and_jitter_together_are_refused():
  with pytest.raises(ValueError, match="one of them"):
    robowriter_dmc.load("plane_text", task_kwargs=dict(surface_offset=(0.01, 0, 0, 0),
                                                       surface_jitter=True))
