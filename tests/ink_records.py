"""Recorded tips for the ink tests: a stand-in for a task's record, and strokes to feed it."""

import numpy as np


class Record:
  """Stands in for a task: `inked_since` over fixed arrays, revealed a few steps at a time."""

  def __init__(self, tip, inked, width=None):
    self.tip, self.inked, self.steps = np.asarray(tip, float), np.asarray(inked, bool), 0
    self.width = np.where(self.inked, 5e-4, 0.0) if width is None else np.asarray(width, float)

  def inked_since(self, step):
    return self.tip[step:self.steps], self.inked[step:self.steps], self.width[step:self.steps]


def wobbly_strokes(rng, strokes=6, points=400):
  """Tip samples of pen-down curves with pen-up gaps, and a 1e-5 m tremor."""
  tip, inked = [], []
  for number in range(strokes):
    t = np.linspace(0, 1, points)[:, None]
    curve = np.hstack([0.03 * t + 0.01 * number, 0.01 * np.sin(8 * t), 0 * t])
    tip += [curve + rng.normal(0, 1e-5, curve.shape), np.tile(curve[-1] + [0, 0, 0.01], (20, 1))]
    inked += [np.ones(points, bool), np.zeros(20, bool)]
  return np.concatenate(tip), np.concatenate(inked)


def feed(trail, record, chunk):
  """Reveals `record` to `trail` `chunk` steps at a time, as an episode's frames do."""
  for steps in range(chunk, len(record.tip) + chunk, chunk):
    record.steps = min(steps, len(record.tip))
    trail.update(record)


def point_to_lines(points, lines):
  """(N,) each point's distance to the nearest of the (K, 2, 3) lines."""
  start, end = lines[:, 0], lines[:, 1]
  along = end - start
  fraction = np.clip(np.einsum("kd,nkd->nk", along, points[:, None] - start) /
                     np.maximum(np.einsum("kd,kd->k", along, along), 1e-30), 0, 1)
  nearest = start + fraction[..., None] * along
  return np.linalg.norm(points[:, None] - nearest, axis=2).min(axis=1)


def brush_widths(tip, inked, rng):
  """Widths that swell and thin between 1 mm and 6 mm along each stroke, with a little noise, m."""
  phase = np.cumsum(inked) / 150.0
  width = 3.5e-3 + 2.5e-3 * np.sin(phase) + rng.normal(0, 2e-5, len(tip))
  return np.where(inked, width, 0.0)
