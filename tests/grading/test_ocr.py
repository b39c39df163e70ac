"""The ink reads back as the text: Tesseract on pictures of what was written."""

import difflib
import functools

import numpy as np
import pytest

import robowriter_dmc
from robowriter_dmc import runner
from robowriter_dmc.grading import ocr
from robowriter_dmc.planning import geometry
from robowriter_dmc.planning import glyphs
from robowriter_dmc.planning import layout
from tests import names

pytestmark = pytest.mark.skipif(not ocr.available(), reason="needs tesseract (make setup)")

_MIXED = "Li Ang 李昂 2025531120"


def _squeeze(text):
  return "".join(text.split())


def _planned_ink(text, **kwargs):
  result = layout.layout_text(text, **kwargs)
  return [geometry.sample_stroke(s.segments, 0.0005) for s in result.strokes], result.height_m


@functools.lru_cache(maxsize=None)
def _written(task_name, text):
  env = robowriter_dmc.load(task_name, task_kwargs={"text": text})
  timestep = env.reset()
  while not timestep.last():
    timestep = env.step(np.zeros(env.action_spec().shape))
  return env, timestep


def test_a_mixed_text_runs_through_plane_text_to_the_end():
  env, timestep = _written("plane_text", _MIXED)
  assert timestep.discount == 0.0  # ended back at the start pose, not by the time limit
  assert "".join(box.char for box in env.task.layout.boxes) == _squeeze(_MIXED)
  sources = {g.source for g in glyphs.glyphs_for(_MIXED).values()}
  assert sources == {"hershey:futural", "hanzi"}
  assert len(env.task.ink_polylines()) == len(env.task.layout.strokes)


def test_the_simulated_ink_reads_back_as_the_text():
  env, _ = _written("plane_text", _MIXED)
  read = ocr.read_ink(env.task.ink_polylines(), env.task.layout.height_m)
  assert _squeeze(read) == _squeeze(_MIXED)


@pytest.mark.parametrize("text", [
    "Hello World, UR5e!",
    "The quick brown fox jumps over the lazy dog? 0123456789",
    "abcde1234, sdada.w",
    "Pack my box with five dozen liquor jugs.",
    "Sphinx of black quartz, judge my vow!",
])
def test_latin_text_reads_back_exactly(text):
  polylines, height_m = _planned_ink(text)
  assert ocr.read_ink(polylines, height_m, languages="eng") == text


@functools.lru_cache(maxsize=None)
def _simulated_ink(text):
  env = robowriter_dmc.load("plane_text", task_kwargs={"text": text})
  runner.run_episode(env)
  return env.task.ink_polylines(), env.task.layout.height_m


@pytest.mark.parametrize("text, languages", [
    ("Nguyễn Thị Ánh", "vie"),  # marks stacked (ễ), a tone below (ị)
    ("Ελένη Дмитрий", "ell+rus"),  # Hershey's Greek and Cyrillic, a tonos
    ("Zoë Łukasz", "pol+fra"),  # a diaeresis, a letter with a bar
])
def test_names_with_marks_written_by_the_arm_read_back_exactly(text, languages):
  # What the simulated tip inked, read with Tesseract's models of those languages.
  polylines, height_m = _simulated_ink(text)
  assert ocr.read_ink(polylines, height_m, languages=languages) == text


@pytest.mark.parametrize("text", ["José Müller", "Małgorzata Żółkiewska", "Antonín Dvořák",
                                  "Øystein Ødegård", "Jürgen Groß", "Guðrún Jónsdóttir"])
def test_names_with_marks_read_back_exactly_in_their_languages(text):
  polylines, height_m = _planned_ink(text)
  assert ocr.read_ink(polylines, height_m, languages=dict(names.ROSTER)[text]) == text


def test_chinese_text_reads_back_mostly():
  # Tesseract is trained on printed Chinese, not on centre lines: it confuses
  # a few look-alikes (杨/视), so this asks for most characters, not all.
  text = "张三杨天成吴梓杰你好世界机器人写字"
  polylines, height_m = _planned_ink(text)
  read = _squeeze(ocr.read_ink(polylines, height_m, languages="chi_sim"))
  assert difflib.SequenceMatcher(None, read, text).ratio() >= 0.75


def test_the_picture_is_black_ink_on_white():
  polylines, height_m = _planned_ink("Hi")
  image = ocr.ink_image(polylines, height_m)
  assert image.dtype == np.uint8 and image.ndim == 2
  assert image.max() == 255 and image.min() == 0
  assert 0.02 < (image < 128).mean() < 0.3


def test_the_brush_reads_back_as_well_as_the_pen():
  # The brush's simulated ink, drawn at the widths it left, against the pen's line (the
  # plan drawn as a felt pen: the pen's simulated ink is within 0.03 mm of it).
  text = "张三杨天成吴梓杰你好世界机器人写字"
  polylines, height_m = _planned_ink(text)
  pen = _squeeze(ocr.read_ink(polylines, height_m, languages="chi_sim"))
  env = robowriter_dmc.load("plane_text", task_kwargs={"text": text, "pen": "brush"})
  runner.run_episode(env)
  brush = _squeeze(ocr.read_ink(env.task.ink_polylines(), env.task.layout.height_m,
                                languages="chi_sim", widths=env.task.ink_widths()))
  ratios = {name: difflib.SequenceMatcher(None, read, text).ratio()
            for name, read in (("pen", pen), ("brush", brush))}
  assert ratios["pen"] >= 0.75
  assert ratios["brush"] >= ratios["pen"] - 1.5 / len(text), ratios  # a character at most


@pytest.mark.parametrize("a, b, distance", [("kitten", "sitting", 3), ("UR5e", "URSe", 1),
                                            ("", "abc", 3), ("same", "same", 0)])
def test_edit_distance_counts_the_fewest_edits(a, b, distance):
  assert ocr.edit_distance(a, b) == ocr.edit_distance(b, a) == distance
