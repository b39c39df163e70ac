"""How legible a class's names are: Tesseract's character error rate on the ink.

    MUJOCO_GL=egl .venv/bin/python bench/names_ocr.py

Every name of the test roster (tests/names.py: 42 names in Latin with marks,
Vietnamese, pinyin, Greek and Cyrillic) is laid out alone, drawn from its plan
and read by `grading.ocr.read_ink` with the Tesseract models listed beside
it; three of them are also written by a simulated `plane_text` episode and
read from the ink the simulated tip left. The character error rate is the
edit distance between reading and name over the name's length (spaces
count). Needs Tesseract and the models in .ci/system-packages.
"""

import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), os.pardir))  # for tests/names.py
import robowriter_dmc
from robowriter_dmc import runner
from robowriter_dmc.grading import ocr
from robowriter_dmc.planning import geometry
from robowriter_dmc.planning import layout
from tests import names

_SIMULATED = (("Nguyễn Thị Ánh", "vie"), ("Ελένη Дмитрий", "ell+rus"), ("Zoë Łukasz", "pol+fra"))


def _report(kind, text, languages, read):
  errors = ocr.edit_distance(read, text)
  print(f"{kind:9} {languages:8} {text:24} read {read!r:28} CER {errors / len(text):.3f}")
  return errors, len(text)


def main():
  start = time.perf_counter()
  planned = []
  for text, languages in names.ROSTER:
    result = layout.layout_text(text)
    ink = [geometry.sample_stroke(s.segments, 0.0005) for s in result.strokes]
    planned.append(_report("plan", text, languages,
                           ocr.read_ink(ink, result.height_m, languages=languages)))
  simulated = []
  for text, languages in _SIMULATED:
    env = robowriter_dmc.load("plane_text", task_kwargs={"text": text})
    runner.run_episode(env)
    read = ocr.read_ink(env.task.ink_polylines(), env.task.layout.height_m, languages=languages)
    simulated.append(_report("simulated", text, languages, read))
  for kind, results in (("plan", planned), ("simulated", simulated)):
    errors, length = np.sum(results, axis=0)
    exact = sum(e == 0 for e, _ in results)
    print(f"{kind}: {len(results)} names, {exact} read exactly, character error rate "
          f"{errors / length:.3f} ({errors} of {length} characters)")
  print(f"{time.perf_counter() - start:.0f} s")


if __name__ == "__main__":
  main()
