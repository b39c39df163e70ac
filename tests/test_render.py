"""The ink in pictures and video frames: the trail's simplified lines and the renderer's reuse."""

import numpy as np
import pytest

from robowriter_dmc import render
from robowriter_dmc import suite
from robowriter_dmc import runner


class _Record:
  """Stands in for a task: `inked_since` over fixed arrays, revealed a few steps at a time."""

  def __init__(self, tip, inked):
    self.tip, self.inked, self.steps = np.asarray(tip, float), np.asarray(inked, bool), 0

  def inked_since(self, step):
    return self.tip[step:self.steps], self.inked[step:self.steps]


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


@pytest.fixture(scope="module")
def written_env():
  env = suite.load("plane_text", task_kwargs={"text": "Hi"})
  runner.run_episode(env, progress=False)
  return env


def test_a_frame_drawn_from_the_trail_equals_one_drawn_from_scratch(written_env):
  """The renderer keeps last frame's lines in the scene: that must not change a pixel."""
  env = written_env
  record = env.task.tip_record()
  trail = render.InkTrail(env.task.surface)
  reused = render.Renderer(env.physics, "top_down", 320, 240, fast=True)
  scratch = render.Renderer(env.physics, "top_down", 320, 240, fast=True)
  steps = len(record["time"])

  class _Growing:
    shown = 0

    def inked_since(self, step):
      tip, inked = env.task.inked_since(step)[:2]
      keep = max(0, self.shown - step)
      return tip[:keep], inked[:keep]

  growing = _Growing()
  try:
    for fraction in (0.3, 0.5, 0.8, 1.0):
      growing.shown = int(fraction * steps)
      trail.update(growing)
      np.testing.assert_array_equal(reused.render(trail), scratch.render(trail.segments()))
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
    image = renderer.render(trail.segments())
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
