"""The InkML samples that ship with the package, made reproducibly.

    .venv/bin/python examples/make_inkml_samples.py                   # li_ang.inkml
    .venv/bin/python examples/make_inkml_samples.py --svc FILE.svc    # and bdalab_loops.inkml

`li_ang`: "Li Ang" set by `planning/layout.layout_text` in the Hershey script
font at a 12 mm cap height, as a signature on a tablet. Each stroke is
written at the speed of the two-thirds power law of human movement
(Lacquaniti, Terzuolo and Viviani, 1983: v = g kappa^(-1/3), so a hand slows
where its path bends, and nearly stops at a sharp corner), at most 80 mm/s
and 40 mm/s on average, starting and ending at rest, sampled at 200 Hz,
and pressed hard at its start and lightly at its tail (a calligrapher's Dun
and Ti). The pen lifts between strokes at
0.15 m/s plus 0.12 s. Stored as a tablet stores them: ticks of 0.01 mm,
milliseconds, 1024 force levels, Y down the page; a traceGroup a word, and
one a character in it.

`bdalab_loops`: BDALab's recording from the handwriting-sample repository
(MIT), `examples/svc_data/jack_18-07-2014_M_0006_Doe_12-10-2020.svc`,
converted sample by sample: a trace per run of pen-down samples and a
`type="penUp"` trace per run in the air; the values kept as recorded (Y
turned, as the SVC's y runs up the page); the resolution and force range
those of the device that repository's package assumes (a Wacom Cintiq 16:
5080 lines per inch, force 0 to 32767). Pass the file: this script checks
it is that one (by its SHA-256) and converts nothing else.

The output is byte for byte the same on every run (tests/planning/handwriting
checks `li_ang`).
"""

import argparse
import hashlib
import os
import xml.etree.ElementTree as ElementTree

import numpy as np

from robowriter_dmc.planning import geometry
from robowriter_dmc.planning import handwriting
from robowriter_dmc.planning import layout
from robowriter_dmc.planning import lookahead

_INKML = "http://www.w3.org/2003/InkML"
_XML_ID = "{http://www.w3.org/XML/1998/namespace}id"
_OUT = os.path.dirname(handwriting.sample_path("li_ang"))

_TEXT, _FONT, _HEIGHT_M = "Li Ang", "hershey:scripts", 0.012
_SPEED_MPS, _TRAVEL_MPS, _LIFT_S = 0.04, 0.15, 0.12
# The power law's fastest speed, the span its curvature is read over, and the length over
# which a stroke starts from rest and comes to rest.
_TOP_SPEED_MPS, _BEND_WINDOW_M, _RAMP_M = 0.08, 5e-4, 1e-3
_RATE_HZ = 200
_SAMPLE_STEP_M = 2e-5  # the dense polyline each stroke's samples are taken on
_TICKS_PER_MM, _FORCE_LEVELS, _MARGIN_MM = 100, 1024, 10

_SVC_SHA256 = "369c353956af9f99e75853e1cf911841e5914398ad75d6f4fca36e61af05148f"
_SVC_SOURCE = ("BDALab/handwriting-sample (MIT licence, (c) 2022 Brain Diseases Analysis "
               "Laboratory), commit 8dde2aa5, "
               "examples/svc_data/jack_18-07-2014_M_0006_Doe_12-10-2020.svc")
_SVC_LINES_PER_INCH, _SVC_FORCE_MAX = 5080, 32767


def _element(parent, tag, text=None, **attributes):
  attributes = {(_XML_ID if key == "xml_id" else key): str(value)
                for key, value in attributes.items()}
  element = ElementTree.SubElement(parent, f"{{{_INKML}}}{tag}", attributes)
  element.text = text
  return element


def _ink(annotations, channels, resolutions, rate_hz=None):
  """An <ink> root with its annotations and a context "ctx" for the given channels.

  Args:
    annotations: ((type, text), ...).
    channels: ((name, attributes), ...), in the order a point gives them.
    resolutions: ((channel, ticks, per-unit), ...).
    rate_hz: the sample rate to declare as uniform, or None.
  """
  ElementTree.register_namespace("", _INKML)
  ink = ElementTree.Element(f"{{{_INKML}}}ink")
  for kind, text in annotations:
    _element(ink, "annotation", text, type=kind)
  context = _element(_element(ink, "definitions"), "context", xml_id="ctx")
  source = _element(context, "inkSource", xml_id="tablet")
  trace_format = _element(source, "traceFormat")
  for name, attributes in channels:
    _element(trace_format, "channel", name=name, **attributes)
  if rate_hz:
    _element(source, "sampleRate", uniform="true", value=rate_hz)
  properties = _element(source, "channelProperties")
  for channel, ticks, per in resolutions:
    _element(properties, "channelProperty", channel=channel, name="resolution", value=ticks,
             units=per)
  return ink


def _trace(parent, rows, **attributes):
  """A <trace> of integer rows, a point each."""
  text = ", ".join(" ".join(str(int(v)) for v in row) for row in rows)
  return _element(parent, "trace", text, **attributes)


def _write(ink, path):
  ElementTree.indent(ink, "  ")
  with open(path, "wb") as out:
    ElementTree.ElementTree(ink).write(out, encoding="utf-8", xml_declaration=True)
    out.write(b"\n")
  print(f"wrote {path}")


def _force(u):
  """The synthetic force along a stroke, 0 to 1, at `u` from 0 (its start) to 1 (its end)."""
  body = 0.45
  press = (0.92 - body) * np.exp(-u / 0.08)  # Dun: the press where the pen lands
  tail = np.clip((u - 0.7) / 0.3, 0.0, 1.0)  # Ti: the lift to a light tail
  return (body + press) * (1.0 - 0.8 * tail ** 2)


def _stroke_samples(segments):
  """(points (N, 2) m, u (N,) from 0 to 1, duration s) of one stroke at a hand's speed.

  The speed is the two-thirds power law's, g kappa^(-1/3), at most
  `_TOP_SPEED_MPS`, times a ramp from rest over `_RAMP_M` at each end; g
  makes the mean speed `_SPEED_MPS`.
  """
  dense = geometry.sample_stroke(segments, _SAMPLE_STEP_M)
  arc = geometry.cumulative_length(dense)
  length = arc[-1]
  bend = np.maximum(lookahead.curvature(dense, _BEND_WINDOW_M), 1e-6)
  ramp = np.sqrt(np.clip(np.minimum(arc, length - arc) / _RAMP_M, 0.0, 1.0))

  def duration(gain):
    speed = np.minimum(gain * bend ** (-1 / 3), _TOP_SPEED_MPS) * ramp
    middle = (speed[1:] + speed[:-1]) / 2
    return np.concatenate([[0.0], np.cumsum(np.diff(arc) / np.maximum(middle, 1e-6))])

  low, high = 1e-4, 1.0  # the gain, by bisection: the mean speed is _SPEED_MPS
  for _ in range(60):
    gain = (low + high) / 2
    low, high = (gain, high) if length / duration(gain)[-1] < _SPEED_MPS else (low, gain)
  time_s = duration(gain)
  samples = max(2, int(np.ceil(time_s[-1] * _RATE_HZ)))
  u = np.interp(np.arange(samples + 1) / _RATE_HZ, time_s, arc) / length
  points = np.stack([np.interp(u * length, arc, axis) for axis in dense.T], axis=1)
  return points, u, samples / _RATE_HZ


def li_ang(out):
  """Writes li_ang.inkml into `out`."""
  text_layout = layout.layout_text(_TEXT, height_m=_HEIGHT_M, font=_FONT)
  strokes, start_s, end = [], 0.0, None
  for stroke in text_layout.strokes:
    points, u, duration_s = _stroke_samples(stroke.segments)
    if end is not None:
      gap_s = np.linalg.norm(points[0] - end) / _TRAVEL_MPS + _LIFT_S
      start_s += np.ceil(gap_s * _RATE_HZ) / _RATE_HZ  # on the tablet's 200 Hz clock
    times = start_s + np.arange(len(points)) / _RATE_HZ
    strokes.append((stroke.char_index, points, times, _force(u)))
    start_s, end = times[-1], points[-1]
  every = np.concatenate([points for _, points, _, _ in strokes])
  left_m = every[:, 0].min() - _MARGIN_MM * 1e-3
  top_m = every[:, 1].max() + _MARGIN_MM * 1e-3
  ink = _ink([("truth", _TEXT),
              ("source", "written by examples/make_inkml_samples.py from the package's Hershey "
                         "script glyphs; the force and times are synthetic")],
             [("X", dict(type="integer", units="mm")), ("Y", dict(type="integer", units="mm")),
              ("T", dict(type="integer", units="ms")),
              ("F", dict(type="integer", min=0, max=_FORCE_LEVELS - 1))],
             [("X", _TICKS_PER_MM, "1/mm"), ("Y", _TICKS_PER_MM, "1/mm")], rate_hz=_RATE_HZ)
  words, index = [], 0
  for word in _TEXT.split(" "):
    words.append(range(index, index + len(word)))
    index += len(word) + 1
  for number, word in enumerate(words):
    word_group = _element(ink, "traceGroup", xml_id=f"word{number + 1}", contextRef="#ctx")
    _element(word_group, "annotation", _TEXT[word.start:word.stop], type="truth")
    for char_index in word:
      char_group = _element(word_group, "traceGroup")
      _element(char_group, "annotation", _TEXT[char_index], type="truth")
      for index, points, times, force in strokes:
        if index == char_index:
          ticks = np.rint(np.stack([(points[:, 0] - left_m) * 1e3 * _TICKS_PER_MM,
                                    (top_m - points[:, 1]) * 1e3 * _TICKS_PER_MM,
                                    times * 1e3, force * (_FORCE_LEVELS - 1)], axis=1))
          _trace(char_group, ticks)
  _write(ink, os.path.join(out, "li_ang.inkml"))


def bdalab_loops(svc_path, out):
  """Writes bdalab_loops.inkml into `out`, from BDALab's SVC file at `svc_path`."""
  with open(svc_path, "rb") as svc:
    data = svc.read()
  if hashlib.sha256(data).hexdigest() != _SVC_SHA256:
    raise ValueError(f"{svc_path} is not the SVC file this sample is made from ({_SVC_SOURCE}, "
                     f"SHA-256 {_SVC_SHA256})")
  # The first line is a count of samples (606, one short of the 607 there): every row is read,
  # as the repository's own reader reads them.
  rows = np.array(data.decode("ascii").split()[1:], dtype=np.int64).reshape(-1, 7)
  # Columns: x, y, time (ms), pen down (1) or up (0), azimuth, tilt (0.1 deg), pressure.
  x, y, time_ms, down, azimuth, tilt, pressure = rows.T
  ink = _ink([("source", _SVC_SOURCE + ", converted by examples/make_inkml_samples.py"),
              ("note", f"The SVC file states no device; the resolution ({_SVC_LINES_PER_INCH} "
                       f"lines per inch) and the force range (0 to {_SVC_FORCE_MAX}) are those "
                       "the handwriting-sample package assumes, a Wacom Cintiq 16's. Y is turned "
                       "(Y = the largest y - y): the SVC's y runs up the page, InkML's down.")],
             [("X", dict(type="integer", units="in")), ("Y", dict(type="integer", units="in")),
              ("T", dict(type="integer", units="ms")),
              ("F", dict(type="integer", min=0, max=_SVC_FORCE_MAX)),
              ("OA", dict(type="integer", units="deg")),
              ("OE", dict(type="integer", units="deg"))],
             [("X", _SVC_LINES_PER_INCH, "1/in"), ("Y", _SVC_LINES_PER_INCH, "1/in"),
              ("OA", 10, "1/deg"), ("OE", 10, "1/deg")])
  points = np.stack([x, y.max() - y, time_ms, pressure, azimuth, tilt], axis=1)
  starts = np.flatnonzero(np.diff(down, prepend=-1))
  for start, stop in zip(starts, list(starts[1:]) + [len(rows)]):
    kind = {} if down[start] else dict(type="penUp")
    _trace(ink, points[start:stop], contextRef="#ctx", **kind)
  _write(ink, os.path.join(out, "bdalab_loops.inkml"))


def main():
  parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
  parser.add_argument("--out", default=_OUT, help="the folder to write into (the package's "
                      "samples folder by default)")
  parser.add_argument("--svc", help="BDALab's SVC file, to make bdalab_loops.inkml too")
  args = parser.parse_args()
  li_ang(args.out)
  if args.svc:
    bdalab_loops(args.svc, args.out)


if __name__ == "__main__":
  main()
