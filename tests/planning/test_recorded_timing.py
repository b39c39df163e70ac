"""The recorded timing: a writer's pace replayed along a stroke, slowed by one factor to fit."""

import dataclasses

import numpy as np
import pytest

from robowriter_dmc.planning import geometry
from robowriter_dmc.planning import layout
from robowriter_dmc.planning import lookahead
from robowriter_dmc.planning import plan
from robowriter_dmc.planning import recorded_timing
from robowriter_dmc.planning import surfaces

_STEP_M = 0.0005
_PLANE = surfaces.Plane(0.1)


def _stroke(xs_m, times_s, force=None):
  """A straight stroke along x through `xs_m`, recorded at `times_s`."""
  points = np.column_stack([xs_m, np.full(len(xs_m), 0.3)])
  return layout.Stroke(segments=tuple(np.stack([a, b]) for a, b in zip(points[:-1], points[1:])),
                       char="", char_index=0, time_s=np.asarray(times_s, dtype=float),
                       force=None if force is None else np.asarray(force, dtype=float))


def _pieces(stroke):
  return [_PLANE.project(geometry.sample_segment(s, _STEP_M)) for s in stroke.segments]


def test_the_law_passes_each_vertex_at_its_recorded_time():
  arc = np.array([0.0, 0.01, 0.02, 0.05])
  time = np.array([3.0, 3.1, 3.5, 3.6])  # the document's clock: shifted to 0
  law = recorded_timing.replayed(arc, time, smoothing_s=1e-9)
  assert law.duration_s == pytest.approx(0.6, abs=0.002) and law.length == 0.05
  for a, t in zip(arc, time - 3.0):
    assert law.at(t)[0] == pytest.approx(a, abs=1e-9)
  assert law.at(0.3)[1] == pytest.approx(0.01 / 0.4)  # the mean speed between two vertices


def test_smoothing_brings_the_stroke_to_rest_and_keeps_its_length():
  law = recorded_timing.replayed([0.0, 0.1], [0.0, 0.5], smoothing_s=0.02)
  assert law.speed[0] == law.speed[-1] == 0.0 and law.length == pytest.approx(0.1)
  assert law.speed.max() == pytest.approx(0.2, rel=0.01)
  assert np.abs(np.diff(law.speed)).max() / law.clock_s <= 0.2 / 0.02 * 1.01


def test_the_factor_needed_is_the_larger_of_the_speeds_and_the_accelerations():
  path = np.column_stack([np.linspace(0, 0.2, 401), np.zeros(401), np.zeros(401)])
  law = recorded_timing.replayed([0.0, 0.2], [0.0, 0.5], smoothing_s=0.05)  # 0.4 m/s
  caps = np.full(len(path), 0.1)
  assert recorded_timing.needed_scale(law, path, caps, 1e6, 0.001) == pytest.approx(4.0, rel=0.01)
  accel = np.abs(np.gradient(law.speed, law.clock_s)).max()  # 0.4 m/s within 50 ms
  assert recorded_timing.needed_scale(law, path, np.full(len(path), 10.0), accel / 9, 0.001) == (
      pytest.approx(3.0, rel=0.01))
  assert recorded_timing.needed_scale(law, path, np.full(len(path), 10.0), 1e6, 0.001) == 1.0


def test_a_stroke_with_times_is_one_move_at_its_pace_and_one_without_is_the_look_aheads():
  timing = recorded_timing.RecordedTiming()
  stroke = _stroke([0.0, 0.01, 0.02], [0.0, 0.4, 0.5])
  ((path, law),) = timing.moves(_pieces(stroke), True, _STEP_M, _PLANE, stroke=stroke)
  assert isinstance(law, recorded_timing.ReplayLaw) and law.length == pytest.approx(0.02)
  assert law.time_scale == law.needed_scale >= 1.0
  np.testing.assert_allclose(path[[0, -1], 0], [0.0, 0.02], atol=1e-15)
  untimed = dataclasses.replace(stroke, time_s=None)
  blended = lookahead.BlendedTiming().moves(_pieces(untimed), True, _STEP_M, _PLANE)
  mine = timing.moves(_pieces(untimed), True, _STEP_M, _PLANE, stroke=untimed)
  assert len(mine) == len(blended)
  for (p, a), (q, b) in zip(mine, blended):
    np.testing.assert_array_equal(p, q)
    np.testing.assert_array_equal(a.s, b.s)


def test_a_recorded_corner_is_rounded_and_each_vertex_keeps_its_time():
  # A tablet's trace turns at its samples: unrounded, the pen's velocity turned within a tick
  # there however slow the writer was (the elbow took 50 rad/s^2 on the "Li Ang" sample).
  timing = recorded_timing.RecordedTiming()
  corner = np.array([[0.0, 0.3], [0.01, 0.3], [0.01, 0.31]])
  stroke = layout.Stroke(segments=(corner[:2], corner[1:]), char="", char_index=0,
                         time_s=np.array([0.0, 0.3, 0.6]))
  pieces = _pieces(stroke)
  ((path, law),) = timing.moves(pieces, True, _STEP_M, _PLANE, stroke=stroke)
  sharp = np.concatenate([pieces[0], pieces[1][1:]])
  assert np.degrees(lookahead.turning_angles(sharp)).max() == pytest.approx(90.0)
  turns = np.degrees(lookahead.turning_angles(path))  # the same 90 degrees, over 1.5 mm
  assert turns.sum() == pytest.approx(90.0, abs=1e-6) and turns.max() < 50.0
  assert (turns > 1.0).sum() >= 3
  # Within the smoothing's 0.5 mm sigma of the corner, and on it elsewhere.
  assert np.abs(path[:, 2] - 0.1).max() < 1e-12
  assert geometry.polyline_length(path) == pytest.approx(0.02, abs=3e-4)
  # The corner's vertex is passed at its recorded time (stretched by K), where the path turns.
  t_corner = 0.3 * law.time_scale + timing.replay_smoothing_s * law.time_scale
  s_corner = law.at(t_corner)[0]
  bend = np.argmax(lookahead.turning_angles(path))
  assert s_corner == pytest.approx(geometry.cumulative_length(path)[bend], abs=1e-3)


def test_uniformly_slows_every_replayed_stroke_by_the_largest_factor():
  quick = _stroke([0.0, 0.1], [0.0, 0.1])  # 1 m/s: 3.3 times the 0.3 m/s limit
  calm = _stroke([0.0, 0.01], [0.0, 0.5])  # 2 cm/s
  text = layout.Layout(strokes=(quick, calm), boxes=(), height_m=0.01)
  timing = recorded_timing.RecordedTiming(pen_accel_mps2=1000.0)  # only the speed binds
  moves = plan.plan_strokes(text, _PLANE, timing)
  replays = [m for m in moves if isinstance(m.law, recorded_timing.ReplayLaw)]
  assert [m.law.needed_scale > 1 for m in replays] == [True, False]
  slowed, scale = recorded_timing.uniformly(moves)
  assert scale == replays[0].law.needed_scale == pytest.approx(1.0 / 0.3, rel=0.05)
  assert recorded_timing.time_scale_of(slowed) == scale
  laws = [m.law for m in slowed if isinstance(m.law, recorded_timing.ReplayLaw)]
  assert [law.time_scale for law in laws] == [scale, scale]
  assert laws[0].speed.max() <= 0.3 * 1.01
  # Its 0.5 s, and the two moving averages, all stretched.
  assert laws[1].duration_s == pytest.approx((0.5 + 2 * timing.replay_smoothing_s) * scale,
                                             abs=0.01)
  # Pen-up moves, and a plan without a replay, pass unchanged.
  assert all(a is b for a, b in zip(moves, slowed) if not a.pen_down)
  assert recorded_timing.uniformly(moves[:1]) == (moves[:1], None)
  assert recorded_timing.uniformly(moves, 2.0)[1] == 2.0


def test_a_recorded_force_follows_the_stroke_into_the_plans_table():
  stroke = _stroke([0.0, 0.01, 0.03], [0.0, 0.1, 0.2], force=[0.0, 0.5, 1.0])
  text = layout.Layout(strokes=(stroke,), boxes=(), height_m=0.01)
  for timing in (recorded_timing.RecordedTiming(), lookahead.BlendedTiming()):
    moves = plan.plan_strokes(text, _PLANE, timing)
    down = [m for m in moves if m.pen_down]
    force = np.concatenate([m.force for m in down])
    x = np.concatenate([m.points[:, 0] for m in down])
    np.testing.assert_allclose(force, np.interp(x, [0.0, 0.01, 0.03], [0.0, 0.5, 1.0]),
                               atol=0.02)
    assert all(m.force is None for m in moves if not m.pen_down)
    table = plan.Plan(moves, clock_s=0.002).table()
    assert np.isnan(table["force"][~table["pen_down"]]).all()
    assert np.isfinite(table["force"][table["pen_down"]]).all()
