"""The ink in pictures and video frames: the trail's simplified lines and the renderer's reuse."""

import numpy as np
import pytest

from robowriter_dmc import render
from robowriter_dmc import suite
from robowriter_dmc import runner


class _Record:
  """Stands in for a task: `inked_since` over fixed arrays, revealed a few steps at a time."""

  def __init__(self, tip, inked, width=None):
    self.tip, self.inked, self.steps = np.asarray(tip, float), np.asarray(inked, bool), 0
    self.width = np.where(self.inked, 5e-4, 0.0) if width is None else np.asarray(width, float)

  def inked_since(self, step):
    return self.tip[step:self.steps], self.inked[step:self.steps], self.width[step:self.steps]


def _wobbly_strokes(rng, strokes=6, points=400):
  """Tip samples of pen-down curves with pen-up gaps, and a 1e-5 m tremor."""
  tip, inked = [], []
  for number in range(strokes):
    t = np.linspace(0, 1, points)[:, None]
    curve = np.hstack([0.03 * t + 0.01 * number, 0.01 * np.sin(8 * t), 0 * t])
    tip += [curve + rng.normal(0, 1e-5, curve.shape), np.tile(curve[-1] + [0, 0, 0.01], (20, 1))]
    inked += [np.ones(points, bool), np.zeros(20, bool)]
  return np.concatenate(tip), np.concatenate(inked)


def _feed(trail, record, chunk):
  for steps in range(chunk, len(record.tip) + chunk, chunk):
    record.steps = min(steps, len(record.tip))
    trail.update(record)


def _point_to_lines(points, lines):
  start, end = lines[:, 0], lines[:, 1]
  along = end - start
  fraction = np.clip(np.einsum("kd,nkd->nk", along, points[:, None] - start) /
                     np.maximum(np.einsum("kd,kd->k", along, along), 1e-30), 0, 1)
  nearest = start + fraction[..., None] * along
  return np.linalg.norm(points[:, None] - nearest, axis=2).min(axis=1)


def test_trail_lines_stay_within_the_tolerance_of_every_inked_sample():
  tip, inked = _wobbly_strokes(np.random.default_rng(0))
  trail = render.InkTrail(tolerance_m=1e-4)
  _feed(trail, _Record(tip, inked), chunk=17)
  lines = trail.segments()
  assert _point_to_lines(tip[inked], lines).max() <= 1e-4 + 1e-12
  assert len(lines) < inked.sum() / 10  # far fewer lines than samples
  # Continuous within a stroke: each line starts where the one before ended, 6 strokes.
  breaks = np.linalg.norm(lines[1:, 0] - lines[:-1, 1], axis=1) > 1e-12
  assert breaks.sum() == 5


def test_trail_grows_only_at_its_end_and_is_the_same_in_any_chunks():
  tip, inked = _wobbly_strokes(np.random.default_rng(1), strokes=3)
  trail, record = render.InkTrail(), _Record(tip, inked)
  seen = np.zeros((0, 2, 3))
  for steps in range(5, len(tip) + 5, 5):
    record.steps = min(steps, len(tip))
    trail.update(record)
    np.testing.assert_array_equal(trail.committed[:len(seen)], seen)
    seen = trail.committed.copy()
  in_one_go = render.InkTrail()
  _feed(in_one_go, _Record(tip, inked), chunk=len(tip))
  np.testing.assert_array_equal(in_one_go.segments(), trail.segments())


def _brush_widths(tip, inked, rng):
  """Widths that swell and thin between 1 mm and 6 mm along each stroke, with a little noise, m."""
  phase = np.cumsum(inked) / 150.0
  width = 3.5e-3 + 2.5e-3 * np.sin(phase) + rng.normal(0, 2e-5, len(tip))
  return np.where(inked, width, 0.0)


def test_trail_lines_carry_the_ink_width_within_its_tolerance():
  rng = np.random.default_rng(3)
  tip, inked = _wobbly_strokes(rng)
  width = _brush_widths(tip, inked, rng)
  trail = render.InkTrail(tolerance_m=1e-4)
  _feed(trail, _Record(tip, inked, width), chunk=17)
  lines, widths = trail.segments(), trail.widths()
  assert widths.shape == (len(lines),) and widths.min() < 1.5e-3 and widths.max() > 5.5e-3
  assert _point_to_lines(tip[inked], lines).max() <= 1e-4 + 1e-12
  # The vertices are samples: a line's samples run from its start's to its end's. Each is
  # within 0.25 mm of the line's width interpolated, and its ends within 0.25 mm of each
  # other: within 0.375 mm of the line's width, their mean.
  assert trail.width_tolerance_m == pytest.approx(2.5e-4)
  index = {point.tobytes(): k for k, point in enumerate(tip)}
  for (start, end), line_width in zip(lines, widths):
    covered = width[index[start.tobytes()]:index[end.tobytes()] + 1]
    assert np.abs(covered - line_width).max() <= 3.75e-4 + 1e-12
  assert len(lines) < inked.sum() / 5  # still far fewer lines than samples


def test_trail_with_widths_grows_only_at_its_end_and_is_the_same_in_any_chunks():
  rng = np.random.default_rng(4)
  tip, inked = _wobbly_strokes(rng, strokes=3)
  width = _brush_widths(tip, inked, rng)
  trail, record = render.InkTrail(), _Record(tip, inked, width)
  seen, seen_widths = np.zeros((0, 2, 3)), np.zeros(0)
  for steps in range(5, len(tip) + 5, 5):
    record.steps = min(steps, len(tip))
    trail.update(record)
    np.testing.assert_array_equal(trail.committed[:len(seen)], seen)
    np.testing.assert_array_equal(trail.committed_widths[:len(seen)], seen_widths)
    seen, seen_widths = trail.committed.copy(), trail.committed_widths.copy()
  in_one_go = render.InkTrail()
  _feed(in_one_go, _Record(tip, inked, width), chunk=len(tip))
  np.testing.assert_array_equal(in_one_go.segments(), trail.segments())
  np.testing.assert_array_equal(in_one_go.widths(), trail.widths())


def test_contact_that_flickers_for_a_step_does_not_break_the_line():
  t = np.linspace(0, 1, 200)[:, None]
  tip = np.hstack([0.02 * t, 0.02 * t ** 2, 0 * t])
  inked = np.ones(200, bool)
  inked[100] = False
  trail = render.InkTrail(tolerance_m=1e-3)  # wider than the 0.1 mm step
  _feed(trail, _Record(tip, inked), chunk=7)
  lines = trail.segments()
  np.testing.assert_allclose(lines[1:, 0], lines[:-1, 1])


def test_trail_coarsens_to_stay_under_its_line_budget():
  tip, inked = _wobbly_strokes(np.random.default_rng(2), strokes=8)
  trail = render.InkTrail(tolerance_m=1e-6, max_lines=200)
  _feed(trail, _Record(tip, inked), chunk=50)
  assert len(trail.committed) <= 200 and trail.generation >= 1
  assert trail.tolerance_m > 1e-6
  assert _point_to_lines(tip[inked], trail.segments()).max() <= 2 * trail.tolerance_m
  np.testing.assert_allclose(trail.widths(), 5e-4, rtol=1e-12)  # the pen's, coarsened too


@pytest.fixture(scope="module")
def written_env():
  env = suite.load("plane_text", task_kwargs={"text": "Hi"})
  runner.run_episode(env, progress=False)
  return env


@pytest.mark.parametrize("pen", ["ballpoint", "brush"])
def test_a_frame_drawn_from_the_trail_equals_one_drawn_from_scratch(written_env, pen):
  """The renderer keeps last frame's lines in the scene: that must not change a pixel."""
  env = written_env
  tip, inked, width = (field.copy() for field in env.task.inked_since(0))
  if pen == "brush":  # 1 mm to 6 mm: lines 2 px to 3 px wide
    width = _brush_widths(tip, inked, np.random.default_rng(5))
  record = _Record(tip, inked, width)
  trail = render.InkTrail(env.task.surface)
  reused = render.Renderer(env.physics, "top_down", 640, 480, fast=True)
  scratch = render.Renderer(env.physics, "top_down", 640, 480, fast=True)
  try:
    for fraction in (0.3, 0.5, 0.8, 1.0):
      record.steps = int(fraction * len(tip))
      trail.update(record)
      np.testing.assert_array_equal(reused.render(trail),
                                    scratch.render(trail.segments(), trail.widths()))
    assert len(trail.committed) >= 10
    assert np.abs(scratch.render().astype(int) - reused.render(trail)).max() > 100  # ink shows
  finally:
    reused.close()
    scratch.close()


def test_fast_frames_show_the_arm_where_the_physics_has_it(written_env):
  env = written_env
  fast = render.Renderer(env.physics, "overview", 320, 240, fast=True)
  try:
    before = fast.render().astype(int)
    qpos = env.physics.data.qpos.copy()
    env.physics.data.qpos[:6] += 0.3
    env.physics.forward()
    moved = fast.render().astype(int)
  finally:
    env.physics.data.qpos[:] = qpos
    env.physics.forward()
    fast.close()
  assert np.abs(moved - before).mean() > 1.0


def _projected(env, camera, width, height, points):
  """(N, 2) pixel (column, row) of world `points` in a camera's image."""
  from dm_control.mujoco import engine  # pylint: disable=g-import-not-at-top
  matrix = engine.Camera(env.physics, height=height, width=width, camera_id=camera).matrix
  homogeneous = np.hstack([points, np.ones((len(points), 1))]) @ matrix.T
  return homogeneous[:, :2] / homogeneous[:, 2:]


def _ink_mask(image):
  """Pixels of the ink's hue: much bluer than red or green (the paper is white)."""
  red, green, blue = np.moveaxis(image.astype(int), -1, 0)
  return (blue > red + 40) & (blue > green + 40)


@pytest.mark.parametrize("fast", [False, True])
def test_the_pictures_ink_lies_where_the_recorded_tip_was(written_env, fast):
  env, width, height = written_env, 640, 480
  inked = np.concatenate(env.task.ink_polylines())
  trail = render.InkTrail(env.task.surface)
  trail.update(env.task)
  renderer = render.Renderer(env.physics, "top_down", width, height, fast=fast)
  try:
    image = renderer.render(trail.segments(), trail.widths())
  finally:
    renderer.close()
  mask = _ink_mask(image)
  assert mask.sum() > 100  # not blank
  columns, rows = np.round(_projected(env, "top_down", width, height, inked)).astype(int).T
  ink_at_tip = [mask[max(r - 1, 0):r + 2, max(c - 1, 0):c + 2].any() for c, r in zip(columns, rows)]
  assert np.mean(ink_at_tip) > 0.95
  # And no ink where the tip never was: near the writing (the arm's dark blue-grey
  # shading is out of it), every ink pixel within 3 px of a recorded point.
  box = np.zeros_like(mask)
  box[max(rows.min() - 20, 0):rows.max() + 21, max(columns.min() - 20, 0):columns.max() + 21] = True
  mask &= box
  tip_image = np.zeros_like(mask)
  tip_image[np.clip(rows, 0, height - 1), np.clip(columns, 0, width - 1)] = True
  from scipy import ndimage  # pylint: disable=g-import-not-at-top
  near_tip = ndimage.binary_dilation(tip_image, iterations=3)
  assert (mask & ~near_tip).sum() < 0.02 * mask.sum()


def _straight_stroke_record(env, start, end, width_m, samples=400):
  """A record of one straight inked stroke on the paper (at the height the tip inked)."""
  paper_z = env.task.ink_polylines()[0][0, 2]
  t = np.linspace(0, 1, samples)[:, None]
  tip = np.hstack([np.asarray(start) + t * (np.subtract(end, start)), np.full_like(t, paper_z)])
  record = _Record(tip, np.ones(samples, bool), np.full(samples, width_m))
  record.steps = samples
  return record


@pytest.mark.parametrize("fast", [False, True])
def test_a_6_mm_stroke_is_drawn_wider_than_a_1_mm_one(written_env, fast):
  env, width, height = written_env, 1280, 960
  renderer = render.Renderer(env.physics, "top_down", width, height, fast=fast)
  across = {}
  try:
    for stroke_width_m in (6e-3, 1e-3):
      record = _straight_stroke_record(env, (-0.35, 0.3), (-0.15, 0.3), stroke_width_m)
      trail = render.InkTrail(env.task.surface)
      trail.update(record)
      mask = _ink_mask(renderer.render(trail.segments(), trail.widths()))
      (column, row), = np.round(_projected(env, "top_down", width, height,
                                            record.tip[200:201])).astype(int)
      across[stroke_width_m] = mask[row - 20:row + 21, column].sum()
  finally:
    renderer.close()
  # The paper's scale at the stroke, px per m.
  ends = _projected(env, "top_down", width, height, record.tip[[0, -1]])
  px_per_m = np.linalg.norm(ends[1] - ends[0]) / 0.2
  assert abs(across[6e-3] - 6e-3 * px_per_m) <= 1.5, (across, px_per_m)
  # The narrow one at the least width: 2.5 mm in a picture, 2 px in a video frame.
  assert abs(across[1e-3] - (2 if fast else 2.5e-3 * px_per_m)) <= 1.5, (across, px_per_m)
  assert across[6e-3] >= across[1e-3] + 3
