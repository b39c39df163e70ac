"""The paper picture draws the ink at its widths, in the paper's own metres."""

import types

import imageio.v3 as iio
import numpy as np
import pytest
from scipy import ndimage

from robowriter_dmc.planning import layout
from robowriter_dmc.planning import surfaces
from robowriter_dmc.rendering import paper


def _paper_task(strokes):
  """A task with straight ink strokes across x = -0.1..0.1 m: (y, width or (N,) widths) each."""
  x = np.linspace(-0.1, 0.1, 2001)
  lines = [np.stack([x, np.full_like(x, y), np.zeros_like(x)], axis=1) for y, _ in strokes]
  widths = [np.broadcast_to(width, x.shape).astype(float) for _, width in strokes]
  # A small area, so that 1 mm is wider than the narrowest line drawn.
  area = layout.WritingArea(x_min_m=-0.12, y_min_m=0.1, x_max_m=0.12, y_max_m=0.22,
                            min_base_distance_m=0.05)
  return types.SimpleNamespace(area=area, surface=surfaces.Plane(), pen_mode="vertical",
                               plan_polylines=lambda: [],
                               ink_polylines=lambda: lines,
                               ink_widths=lambda: widths)


def _ink_runs_across(path, column_fraction=0.5):
  """Lengths, top to bottom, of the runs of ink-blue pixels down one column of a picture, px."""
  red, green, blue = np.moveaxis(iio.imread(path)[..., :3].astype(int), -1, 0)
  column = ((blue > red + 40) & (blue > green + 40))[:, int(column_fraction * red.shape[1])]
  labels, count = ndimage.label(column)
  return [int((labels == k).sum()) for k in range(1, count + 1)]


def test_a_6_mm_stroke_is_about_6_times_as_wide_as_a_1_mm_one(tmp_path):
  path = str(tmp_path / "paper.png")
  paper.plot(_paper_task([(0.19, 6e-3), (0.13, 1e-3)]), path)
  thick, thin = _ink_runs_across(path)
  assert thin >= 2
  assert 4.5 <= thick / thin <= 7.5, (thick, thin)


def test_a_ballpoint_line_keeps_a_visible_width_and_a_taper_narrows(tmp_path):
  path = str(tmp_path / "paper.png")
  taper = np.linspace(6e-3, 1e-3, 2001)
  paper.plot(_paper_task([(0.19, 5e-4), (0.13, taper)]), path)
  ballpoint, wide_end = _ink_runs_across(path, 0.3)
  _, narrow_end = _ink_runs_across(path, 0.7)
  assert ballpoint >= 2
  assert wide_end > 1.5 * narrow_end, (wide_end, narrow_end)


def test_a_close_up_draws_the_same_stroke_wider_and_keeps_its_width_to_scale(tmp_path):
  task = _paper_task([(0.19, 6e-3), (0.13, 1e-3)])
  whole, close = str(tmp_path / "whole.png"), str(tmp_path / "close.png")
  paper.plot(task, whole)
  paper.plot(task, close, bounds=(-0.05, 0.12, 0.05, 0.20))  # 80 mm high, not 180 mm
  (thick, _), (close_thick, close_thin) = _ink_runs_across(whole), _ink_runs_across(close)
  assert close_thick > 1.8 * thick
  assert 4.5 <= close_thick / close_thin <= 7.5, (close_thick, close_thin)


@pytest.mark.parametrize("bounds", [(0.1, 0.1, 0.0, 0.2), (0.0, 0.1, 0.2),
                                    (0.0, 0.1, float("nan"), 0.2)])
def test_bad_close_up_bounds_are_refused(tmp_path, bounds):
  with pytest.raises(ValueError, match="x_min < x_max"):
    paper.plot(_paper_task([(0.19, 6e-3)]), str(tmp_path / "paper.png"), bounds=bounds)
  assert not (tmp_path / "paper.png").exists()
