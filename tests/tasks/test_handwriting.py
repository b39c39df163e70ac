"""A recorded hand written on the plane and on the sphere: its order, its pace and its pressure.

Every figure is measured from where the simulated tip was.
"""

import functools

import numpy as np
import pytest

import robowriter_dmc
from robowriter_dmc import runner
from robowriter_dmc.control import policies
from robowriter_dmc.grading import checks
from robowriter_dmc.grading import report
from robowriter_dmc.planning import geometry
from robowriter_dmc.planning import handwriting
from tests import inkmls


@functools.lru_cache(maxsize=None)
def _written(task_name, **options):
  """One episode of the two recorded lines, and its figures."""
  kwargs = dict(inkml=inkmls.TWO_LINES, height=inkmls.TWO_LINES_HEIGHT_M, **options)
  env = robowriter_dmc.load(task_name, task_kwargs=kwargs)
  external = options.get("controller") == "external"
  run = runner.run_episode(env, policies.builtin(env) if external else None)
  return env, run, report.evaluate(env.task, wall_time_s=run.wall_s)


def _strokes(env):
  """(time (N,), tip (N, 3)) of each pen-down run of the simulated tip, in the order written."""
  record = env.task.tip_record()
  down = record["pen_down"] > 0.5
  return [(record["time"][a:b], record["tip"][a:b]) for a, b in geometry.runs(down)]


def _half_times(time, tip):
  """The time the tip took over the first and over the second half of a line along x."""
  middle = (tip[0, 0] + tip[-1, 0]) / 2
  crossed = time[np.argmax(tip[:, 0] >= middle)]
  return crossed - time[0], time[-1] - crossed


_CASES = [("plane_handwriting", dict(timing="recorded")),
          ("sphere_handwriting", dict(timing="recorded")),
          ("plane_handwriting", dict(timing="recorded", controller="external")),
          ("plane_handwriting", dict(timing="recorded", contact=True)),
          ("sphere_handwriting", dict(timing="recorded", pen="brush"))]


@pytest.mark.parametrize("task_name, options", _CASES,
                         ids=["-".join([t, *map(str, o.values())]) for t, o in _CASES])
def test_the_ink_follows_the_plan_and_every_check_that_applies_passes(task_name, options):
  env, run, figures = _written(task_name, **options)
  assert run.terminated and run.fault is None
  grade = checks.check_episode(env.task, task_name, run.terminated, figures=figures)
  assert all(c.passed for c in grade), [c for c in grade if not c.passed]
  # The bounds for text; the kinematic pens reach a third of the RMS one.
  rms_mm = 0.3 if options.get("contact") else 0.1
  assert figures.pen_down_line_error_rms_mm < rms_mm and figures.pen_down_line_error_max_mm < 1.0
  assert figures.ink_coverage >= 0.99
  assert figures.ink_polylines == figures.planned_strokes == 2
  assert (figures.hand_strokes, figures.hand_timed_strokes, figures.hand_pressed_strokes) == (
      2, 2, 2)
  assert figures.replay_time_scale == env.task.replay_time_scale >= 1.0
  data = figures.to_json()
  assert report.Figures.from_json(data).to_json() == data


def test_the_traces_are_written_in_their_recorded_order_the_right_way_up():
  env, _, _ = _written("plane_handwriting", timing="recorded")
  (_, upper), (_, lower) = _strokes(env)
  # InkML's y runs down the page: the first trace (y = 0) is the upper line on the sheet.
  assert upper[:, 1].mean() - lower[:, 1].mean() == pytest.approx(0.01 * 3 / 1, rel=0.02)
  assert upper[0, 0] < upper[-1, 0] and lower[0, 0] < lower[-1, 0]  # each left to right


def test_recorded_timing_replays_the_writers_pace_and_blended_does_not():
  recorded = _strokes(_written("plane_handwriting", timing="recorded")[0])
  blended = _strokes(_written("plane_handwriting", timing="blended")[0])
  slow, fast = _half_times(*recorded[0])
  assert slow / fast == pytest.approx(4.0, rel=0.2)  # 20 mm/s, then 80: four times as long
  even_first, even_second = _half_times(*recorded[1])
  assert even_first / even_second == pytest.approx(1.0, rel=0.1)
  first, second = _half_times(*blended[0])
  assert first / second == pytest.approx(1.0, rel=0.1)  # the look-ahead knows no rhythm


def test_a_replay_too_fast_for_the_arm_is_slowed_by_one_factor_for_every_stroke():
  # Drawn three times as large, the fast half runs at 0.24 m/s: twice a 0.12 m/s limit (the
  # acceleration, its limit raised, does not bind).
  env, _, figures = _written("plane_handwriting", timing="recorded", pen_speed=0.12,
                             pen_accel=30.0)
  assert figures.replay_time_scale == pytest.approx(0.24 / 0.12, rel=0.05)
  (time, tip), (even_time, _) = _strokes(env)
  slow_half, fast_half = _half_times(time, tip)
  assert slow_half / fast_half == pytest.approx(4.0, rel=0.2)  # the rhythm is kept
  speed = np.linalg.norm(np.diff(tip, axis=0), axis=1) / np.diff(time)
  assert speed.max() < 0.12 * 1.05  # the simulated tip kept the limit
  # The even line, slow enough alone, is slowed by the same factor: 0.625 s recorded.
  assert even_time[-1] - even_time[0] == pytest.approx(0.625 * 2, abs=0.1)


def test_the_brush_presses_as_hard_as_the_writer_did():
  env, _, _ = _written("sphere_handwriting", timing="recorded", pen="brush")
  heavy, light = (1e3 * np.median(w) for w in env.task.ink_widths())
  # Force 0.9 presses the brush 3.6 mm in: 5.5 mm of ink; force 0.1, 0.6 mm in: 1.7 mm.
  assert heavy == pytest.approx(5.5, abs=0.4) and light == pytest.approx(1.7, abs=0.4)


def test_without_times_or_force_the_look_ahead_and_the_nominal_brush_write_it():
  untimed = inkmls.inkml(inkmls.TWO_LINES_TRACES, channels=("X", "Y"))
  kwargs = dict(inkml=untimed, height=inkmls.TWO_LINES_HEIGHT_M, pen="brush")
  recorded = robowriter_dmc.load("plane_handwriting", task_kwargs=dict(kwargs, timing="recorded"))
  blended = robowriter_dmc.load("plane_handwriting", task_kwargs=kwargs)
  assert recorded.task.replay_time_scale is None
  np.testing.assert_array_equal(recorded.task.plan.table()["position"],
                                blended.task.plan.table()["position"])
  assert np.isnan(blended.task.plan.table()["force"]).all()


def test_the_default_is_the_li_ang_sample_and_the_inkml_is_checked_before_anything_runs():
  env = robowriter_dmc.load("plane_handwriting")
  assert env.task.drawing.recording.source.endswith("li_ang.inkml'")
  assert len(env.task.layout.strokes) == 8
  # A file's path may be a Path, as `sample_path` gives it.
  given = robowriter_dmc.load("plane_handwriting", task_kwargs=dict(
      inkml=handwriting.sample_path("bdalab_loops")))
  assert given.task.drawing.recording.source.endswith("bdalab_loops.inkml'")
  with pytest.raises(ValueError, match="has a DTD"):
    robowriter_dmc.load("plane_handwriting", task_kwargs=dict(
        inkml='<?xml version="1.0"?><!DOCTYPE ink [<!ENTITY a "aaaa">]><ink>&a;</ink>'))
  with pytest.raises(ValueError, match="only the handwriting tasks take it"):
    robowriter_dmc.load("plane_text", task_kwargs=dict(timing="recorded"))
  with pytest.raises(ValueError, match=r"unknown task_kwargs \['svg'\]"):
    robowriter_dmc.load("plane_handwriting", task_kwargs=dict(svg="<svg/>"))
