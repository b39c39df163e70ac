"""Ink comes from where the tip was, never from the plan."""

import numpy as np

from robowriter_dmc.entities import pen as pen_lib
from robowriter_dmc.planning import surfaces
from robowriter_dmc.tasks import ink
from robowriter_dmc.tasks import placement as placement_lib
from robowriter_dmc.tasks import tools

_SHEET = (-1.0, -1.0, 1.0, 1.0)


def test_ink_only_where_the_tip_touched():
  tip = np.column_stack([np.linspace(0, 0.9, 10), np.zeros(10), np.zeros(10)])
  distance = np.array([0.0, 0.0005, -0.0009, 0.002, 0.0, 0.0, 0.05, 0.0, -0.0011, 0.001])
  pen = tools.Ballpoint(pen_lib.Pen())
  width = np.array([pen.touch(d)[0] for d in distance])
  runs = ink.ink_polylines(tip, width)
  assert [len(r) for r in runs] == [3, 2, 1, 1]
  assert ink.ink_runs(width) == [(0, 3), (4, 6), (7, 8), (9, 10)]
  np.testing.assert_array_equal(runs[1], tip[4:6])


def test_no_ink_off_the_sheet_even_on_the_surface():
  tip = np.array([[0.5, 0.5, 0.0], [1.5, 0.5, 0.0], [0.5, 0.5, 0.0]])
  placement = placement_lib.SurfacePlacement(surfaces.Plane(0.0), (0.0, 0.0), _SHEET)
  assert [placement.on_sheet(t) for t in tip] == [True, False, True]


def test_recorder_grows_and_returns_copies():
  recorder = ink.TipRecorder()
  for k in range(5000):  # past the initial capacity
    recorder.append(time=k * 0.002, tip=np.array([k, 0, 0]), target=np.zeros(3), pen_down=1.0,
                    move=0, surface_distance=0.0, pen_axis=np.array([0, 0, -1]),
                    joint_pos=np.zeros(6), joint_vel=np.zeros(6))
  arrays = recorder.arrays()
  assert len(recorder) == 5000 and arrays["tip"].shape == (5000, 3)
  assert arrays["time"].shape == (5000,) and arrays["tip"][-1, 0] == 4999
  arrays["tip"][:] = 0
  assert recorder.arrays()["tip"][-1, 0] == 4999
  recorder.clear()
  assert len(recorder) == 0


def test_recorder_stores_each_field_as_numpy_would_from_a_list():
  """`append` writes a row's doubles straight into the table: the numbers a list would give."""
  recorder = ink.TipRecorder()
  rng = np.random.default_rng(0)
  rows = []
  for k in range(50):
    tip, target, axis = rng.normal(size=3), rng.normal(size=3), rng.normal(size=(3, 3))[:, 1]
    joint_pos, joint_vel = rng.normal(size=6), rng.normal(size=6)
    fields = (k * 0.002, tip, target, bool(k % 2), k // 7, float(rng.normal()), axis,
              joint_pos, joint_vel, np.float64(rng.uniform()), -0.0, np.float32(0.1))
    recorder.append(*fields)
    rows.append([fields[0], *tip, *target, fields[3], fields[4], fields[5], *axis, *joint_pos,
                 *joint_vel, *fields[9:]])
  table = np.array(rows, dtype=float)
  stored = recorder.arrays()
  start = 0
  for key, value in stored.items():
    width = 1 if value.ndim == 1 else value.shape[1]
    expected = table[:, start] if value.ndim == 1 else table[:, start:start + width]
    assert value.tobytes() == np.ascontiguousarray(expected).tobytes(), key
    start += width
