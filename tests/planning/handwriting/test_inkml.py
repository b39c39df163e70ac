"""InkML documents read into a recording: units, contexts, order, channels, and bad input."""

import numpy as np
import pytest

from robowriter_dmc.planning import handwriting
from robowriter_dmc.planning.handwriting import inkml


def _ink(*body, namespace=True):
  xmlns = ' xmlns="http://www.w3.org/2003/InkML"' if namespace else ""
  return f"<ink{xmlns}>{''.join(body)}</ink>"


def _channels(*channels):
  """<channel> elements from "NAME" or "NAME attr=value ..." strings."""
  out = []
  for channel in channels:
    name, *attributes = channel.split()
    pairs = " ".join(f'{a.split("=")[0]}="{a.split("=")[1]}"' for a in attributes)
    out.append(f'<channel name="{name}" {pairs}/>')
  return "".join(out)


def _context(*channels, resolutions=(), id="ctx"):
  """A <definitions> with one context of those channels and resolutions (channel, value, units)."""
  properties = "".join(f'<channelProperty channel="{c}" name="resolution" value="{v}"'
                       + (f' units="{u}"' if u else "") + "/>" for c, v, u in resolutions)
  return (f'<definitions><context xml:id="{id}"><inkSource xml:id="{id}-source">'
          f"<traceFormat>{_channels(*channels)}</traceFormat>"
          f"<channelProperties>{properties}</channelProperties></inkSource></context>"
          "</definitions>")


def _trace(text, **attributes):
  pairs = "".join(f' {key.replace("_", ":")}="{value}"' for key, value in attributes.items())
  return f"<trace{pairs}>{text}</trace>"


def _one(document):
  (trace,) = handwriting.read(document).traces
  return trace


def test_without_units_x_and_y_are_millimetres_and_flagged_and_y_turns_up():
  recording = handwriting.read(_ink(_trace("0 0, 10 0, 10 20")))
  np.testing.assert_allclose(recording.traces[0].xy_m, [[0, 0], [0.01, 0], [0.01, -0.02]])
  assert not recording.units_declared
  assert recording.channels == ("X", "Y") and recording.ignored_channels == ()
  assert not recording.has_time and not recording.has_force and recording.force_scale is None


@pytest.mark.parametrize("channels, resolutions, metres_per_value", [
    (("X units=cm", "Y units=cm"), (), 0.01),
    (("X units=in", "Y units=in"), (), 0.0254),
    (("X units=m", "Y units=m"), (), 1.0),
    (("X units=himetric", "Y units=himetric"), (), 1e-5),
    # A resolution makes values ticks: per its own unit, else per the channel's.
    (("X units=cm", "Y units=cm"), (("X", 1000, "1/cm"), ("Y", 1000, "1/cm")), 1e-5),
    (("X units=in", "Y units=in"), (("X", 5080, "1/in"), ("Y", 5080, "1/in")), 0.0254 / 5080),
    (("X units=dev", "Y units=dev"), (("X", 100, "1/mm"), ("Y", 100, "1/mm")), 1e-5),
    (("X units=cm", "Y units=cm"), (("X", 10, None), ("Y", 10, None)), 1e-3),
])
def test_units_and_resolutions_give_metres(channels, resolutions, metres_per_value):
  recording = handwriting.read(_ink(_context(*channels, resolutions=resolutions),
                                    _trace("3 4, 5 -6", contextRef="#ctx")))
  np.testing.assert_allclose(recording.traces[0].xy_m,
                             np.array([[3, -4], [5, 6]]) * metres_per_value, rtol=1e-12)
  assert recording.units_declared


def test_a_resolution_without_a_unit_on_a_channel_without_one_stays_nominal():
  recording = handwriting.read(_ink(_context("X", "Y", resolutions=[("X", 10, None)]),
                                    _trace("5 5", contextRef="#ctx")))
  np.testing.assert_allclose(recording.traces[0].xy_m, [[0.0005, -0.005]])
  assert not recording.units_declared


def test_orientation_minus_turns_an_axis():
  trace = _one(_ink(_context("X orientation=-ve", "Y orientation=-ve"),
                    _trace("1 2", contextRef="#ctx")))
  np.testing.assert_allclose(trace.xy_m, [[-0.001, 0.002]])


@pytest.mark.parametrize("units, seconds_per_value", [(None, 1e-3), ("ms", 1e-3), ("s", 1.0),
                                                      ("us", 1e-6)])
def test_time_in_seconds(units, seconds_per_value):
  t = "T" + (f" units={units}" if units else "")
  trace = _one(_ink(_context("X", "Y", t), _trace("0 0 10, 1 1 15, 2 2 15", contextRef="#ctx")))
  np.testing.assert_allclose(trace.time_s, np.array([10, 15, 15]) * seconds_per_value)


def test_force_by_its_declared_range_by_percent_or_by_the_recordings_largest():
  ranged = handwriting.read(_ink(_context("X", "Y", "F min=100 max=300"),
                                 _trace("0 0 100, 1 0 200, 2 0 300", contextRef="#ctx")))
  np.testing.assert_allclose(ranged.traces[0].force, [0, 0.5, 1])
  assert ranged.force_scale == "declared range"
  percent = handwriting.read(_ink(_context("X", "Y", "F units=%"),
                                  _trace("0 0 25, 1 0 50", contextRef="#ctx")))
  np.testing.assert_allclose(percent.traces[0].force, [0.25, 0.5])
  assert percent.force_scale == "percent" and percent.has_force
  loose = handwriting.read(_ink(_context("X", "Y", "F units=dev"),
                                _trace("0 0 10, 1 0 20", contextRef="#ctx"),
                                _trace("0 0 40", contextRef="#ctx")))
  assert loose.force_scale == "recording maximum"
  np.testing.assert_allclose(np.concatenate([t.force for t in loose.traces]), [0.25, 0.5, 1])
  assert set(handwriting.FORCE_SCALES) == {r.force_scale for r in (ranged, percent, loose)}


def test_a_force_that_is_zero_throughout_with_no_range_is_no_force():
  recording = handwriting.read(_ink(_context("X", "Y", "F"), _trace("0 0 0, 1 1 0",
                                                                   contextRef="#ctx")))
  assert recording.traces[0].force is None and recording.force_scale is None


def test_missing_t_and_f_per_trace():
  recording = handwriting.read(_ink(
      _context("X", "Y", "T", "F max=1", id="full") + _context("X", "Y", id="bare"),
      _trace("0 0 0 1, 1 1 5 0.5", contextRef="#full"), _trace("2 2", contextRef="#bare")))
  full, bare = recording.traces
  assert full.time_s is not None and full.force is not None
  assert bare.time_s is None and bare.force is None
  assert not recording.has_time and not recording.has_force
  assert recording.channels == ("X", "Y", "T", "F")


def test_other_channels_are_read_and_left_out():
  recording = handwriting.read(_ink(
      "<traceFormat>" + _channels("X", "Y", "OTx units=deg", "S type=boolean")
      + "<intermittentChannels>" + _channels("B1 type=boolean") + "</intermittentChannels>"
      "</traceFormat>", _trace("1 2 -30 T, 3 4 10 F T")))
  np.testing.assert_allclose(recording.traces[0].xy_m, [[0.001, -0.002], [0.003, -0.004]])
  assert recording.ignored_channels == ("OTx", "S", "B1")


def test_trace_groups_nest_in_writing_order_and_pen_up_traces_are_left_out():
  document = _ink(
      _trace("0 0", id="a"),
      '<traceGroup xml:id="g1"><annotation type="truth">x</annotation>',
      _trace("1 0", xml_id="b"),
      "<traceGroup>", _trace("2 0", xml_id="c"), _trace("9 9", type="penUp"),
      _trace("3 0", xml_id="d"), "</traceGroup>",
      _trace("4 0", xml_id="e"), "</traceGroup>",
      '<traceView traceDataRef="#b"/>',
      _trace("5 0", xml_id="f", type="indeterminate"))
  recording = handwriting.read(document)
  assert [t.trace_id for t in recording.traces] == list("abcdef")
  np.testing.assert_allclose([t.xy_m[0, 0] for t in recording.traces],
                             np.arange(6) * 1e-3)
  assert recording.pen_up_traces == 1


def test_the_traces_of_definitions_are_not_written():
  recording = handwriting.read(_ink('<definitions><trace xml:id="kept">9 9</trace></definitions>',
                                    _trace("1 1")))
  assert [t.trace_id for t in recording.traces] == [None]


def test_contexts_set_in_the_stream_referred_to_and_inherited():
  document = _ink(
      _context("X units=cm", "Y units=cm", id="cm"),
      '<definitions><context xml:id="cm-timed" contextRef="#cm"><traceFormat>'
      + _channels("X units=cm", "Y units=cm", "T units=s") + "</traceFormat></context>"
      '<context xml:id="m" contextRef="#cm"><traceFormat>'
      + _channels("X units=m", "Y units=m") + "</traceFormat></context></definitions>",
      _trace("1 0"),  # InkML's default: X, Y in mm
      '<context contextRef="#cm"/>', _trace("1 0"),  # the current context is now cm
      _trace("1 0 2", contextRef="#cm-timed"),  # a trace's own context
      _trace("1 0"),  # ... which did not change the current one
      '<traceGroup contextRef="#m">', _trace("1 0"), "</traceGroup>",
      _trace("1 0"))
  recording = handwriting.read(document)
  np.testing.assert_allclose([t.xy_m[0, 0] for t in recording.traces],
                             [0.001, 0.01, 0.01, 0.01, 1.0, 0.01])
  assert recording.traces[2].time_s[0] == 2.0
  assert not recording.units_declared  # the first trace had no units


def test_a_bare_trace_format_in_the_stream_as_crohme_writes_them():
  document = _ink("<traceFormat>" + _channels("X", "Y", "T") + "</traceFormat>",
                  _trace("1 2 3, 4 5 6", id="0"), namespace=False)
  trace = _one(document)
  np.testing.assert_allclose(trace.time_s, [0.003, 0.006])
  assert trace.trace_id == "0"


def test_a_path_a_string_or_bytes(tmp_path):
  document = _ink(_trace("1 2, 3 4"))
  path = tmp_path / "hand.inkml"
  path.write_text(document, encoding="utf-8")
  for source in (path, str(path), document, document.encode(), "\ufeff\n  " + document):
    np.testing.assert_allclose(_one(source).xy_m, [[0.001, -0.002], [0.003, -0.004]])


def test_a_trace_checks_what_it_is_given():
  with pytest.raises(ValueError, match="time runs backwards at point 2"):
    handwriting.Trace([[0, 0], [1, 1]], time_s=[1.0, 0.5])
  with pytest.raises(ValueError, match="force runs from 0 to 1.5"):
    handwriting.Trace([[0, 0], [1, 1]], force=[0.0, 1.5])
  with pytest.raises(ValueError, match=r"xy_m must have shape \(None, 2\)"):
    handwriting.Trace([0, 0])
  with pytest.raises(ValueError, match="at least one pen-down trace"):
    handwriting.Recording(traces=(), channels=("X", "Y"))


def test_a_folder_is_not_a_document(tmp_path):
  with pytest.raises(ValueError, match="is not a file"):
    handwriting.read(tmp_path)


def test_the_results_are_frozen():
  trace = _one(_ink(_trace("1 2")))
  with pytest.raises(ValueError):
    trace.xy_m[0, 0] = 5
  with pytest.raises(AttributeError):
    trace.trace_id = "x"


_BOMB = ('<?xml version="1.0"?><!DOCTYPE ink [<!ENTITY a "aaaaaaaaaa">'
         + "".join(f'<!ENTITY {chr(98 + i)} "{("&" + chr(97 + i) + ";") * 10}">'
                   for i in range(9))
         + ']><ink xmlns="http://www.w3.org/2003/InkML"><trace>&j;</trace></ink>')
_EXTERNAL = ('<?xml version="1.0"?><!DOCTYPE ink [<!ENTITY secret SYSTEM "file:///etc/passwd">]>'
             '<ink xmlns="http://www.w3.org/2003/InkML"><trace>&secret;</trace></ink>')
_CONTEXT_XY = _context("X", "Y")

# (what, document, what the message must say). Each is a ValueError.
BAD_INPUTS = [
    ("an entity bomb (billion laughs)", _BOMB, "has a DTD"),
    ("an external entity reading /etc/passwd", _EXTERNAL, "has a DTD"),
    ("not well-formed", "<ink><trace>1 2</ink>", "not well-formed XML: mismatched tag"),
    ("SVG, not InkML", '<svg xmlns="http://www.w3.org/2000/svg"/>', "its root element is <{"),
    ("no traces", _ink("<annotation>empty</annotation>"), "no pen-down trace"),
    ("only pen-up traces", _ink(_trace("1 2", type="penUp")), "only 1 of type penUp"),
    ("an empty trace", _ink(_trace("")), "trace 1 has no points"),
    ("a malformed number", _ink(_trace("1 2, 3 4x")), "malformed value 'x' in point 2"),
    ("an exponent", _ink(_trace("1e3 2")), "no exponent"),
    ("a hexadecimal value", _ink(_trace("#10 2")), "hexadecimal"),
    ("a number too large", _ink(_trace("9" * 400 + " 2")), "channel X's value at point 1 is too"),
    ("a point with too many values", _ink(_trace("1 2 3")), "point 1 has more than 2 values"),
    ("a point with too few values", _ink(_trace("1 2, 3")), "point 2 has 1 values"),
    ("a fraction in an integer channel", _ink(_context("X type=integer", "Y"),
                                               _trace("1.5 2", contextRef="#ctx")),
     "declared integer"),
    ("no X channel", _ink(_context("Y", "T"), _trace("1 2", contextRef="#ctx")),
     "has no X channel"),
    ("a channel named twice", _ink(_context("X", "Y", "X"), _trace("1 2 3", contextRef="#ctx")),
     "channel X is declared twice"),
    ("an unknown channel type", _ink(_context("X", "Y type=float"),
                                      _trace("1 2", contextRef="#ctx")),
     "channel Y has type 'float'"),
    ("X in pixels", _ink(_context("X units=px", "Y"), _trace("1 2", contextRef="#ctx")),
     "channel X is in 'px'"),
    ("T in device units", _ink(_context("X", "Y", "T units=dev"),
                                _trace("1 2 3", contextRef="#ctx")), "channel T is in 'dev'"),
    ("a resolution per pixel", _ink(_context("X", "Y", resolutions=[("X", 96, "1/px")]),
                                     _trace("1 2", contextRef="#ctx")),
     "channel X's resolution is per '1/px'"),
    ("a zero resolution", _ink(_context("X", "Y", resolutions=[("Y", 0, "1/mm")]),
                                _trace("1 2", contextRef="#ctx")),
     "resolution of channel Y is 0.0"),
    ("a boolean X", _ink(_context("X type=boolean", "Y"), _trace("T 2", contextRef="#ctx")),
     "channel X is boolean"),
    ("an intermittent F", _ink("<traceFormat>" + _channels("X", "Y") + "<intermittentChannels>"
                               + _channels("F") + "</intermittentChannels></traceFormat>",
                               _trace("1 2 3")), "channel F is intermittent"),
    ("a mapped channel", _ink("<traceFormat><channel name='X'><mapping type='affine'/></channel>"
                              "<channel name='Y'/></traceFormat>", _trace("1 2")),
     "channel X has a <mapping> of type 'affine'"),
    ("F with orientation -ve", _ink(_context("X", "Y", "F orientation=-ve"),
                                     _trace("1 2 3", contextRef="#ctx")),
     "channel F has orientation '-ve'"),
    ("F with max below min", _ink(_context("X", "Y", "F min=5 max=1"),
                                   _trace("1 2 3", contextRef="#ctx")), "max must be above min"),
    ("F outside its declared range", _ink(_context("X", "Y", "F max=1023"),
                                           _trace("1 2 3, 1 2 1100", contextRef="#ctx")),
     "channel F gives 1100 at point 2, outside its range 0 to 1023"),
    ("F negative with no range", _ink(_context("X", "Y", "F"),
                                       _trace("1 2 -3", contextRef="#ctx")),
     "must not be negative"),
    ("an unknown value in F", _ink(_context("X", "Y", "F max=1"),
                                    _trace("1 2 0.5, 2 2 ?", contextRef="#ctx")),
     "channel F has no value at point 2"),
    ("a difference from an unknown value", _ink(_trace("1 ?, '1 '1")),
     "channel Y has no value at point 1"),
    ("a difference with nothing before it", _ink(_trace("'1 2")), "first difference"),
    ("time running backwards", _ink(_context("X", "Y", "T"),
                                     _trace("0 0 10, 1 1 20, 2 2 15", contextRef="#ctx")),
     "time runs backwards at point 3"),
    ("a contextRef to nothing", _ink(_trace("1 2", contextRef="#nowhere")),
     "contextRef='#nowhere' names no <context>"),
    ("a contextRef into another file", _ink(_trace("1 2", contextRef="other.inkml#ctx")),
     "points into another document"),
    ("a context that refers to itself", _ink(
        '<definitions><context xml:id="a" contextRef="#b"/><context xml:id="b" '
        'contextRef="#a"/></definitions>', _trace("1 2", contextRef="#a")),
     "leads back to itself"),
    ("two elements with one id", _ink(_CONTEXT_XY, _CONTEXT_XY, _trace("1 2")),
     "have the id 'ctx'"),
    ("a canvas transform", _ink('<definitions><context xml:id="c"><canvasTransform><mapping '
                                'type="affine"/></canvasTransform></context></definitions>',
                                _trace("1 2", contextRef="#c")), "canvas transforms are not read"),
    ("a split trace", _ink(_trace("1 2", continuation="begin")), "continuation='begin'"),
    ("an unknown trace type", _ink(_trace("1 2", type="hover")), "has type 'hover'"),
    ("traceGroups 10000 deep", _ink("<traceGroup>" * 10_000, _trace("1 2"),
                                    "</traceGroup>" * 10_000), "nest more than 64 deep"),
    ("a missing file", "/no/such/hand.inkml", "inkml='/no/such/hand.inkml': no such file"),
    ("a number for the source", 42, "inkml takes a file's path or the InkML itself"),
]


@pytest.mark.parametrize("what, document, message", BAD_INPUTS, ids=[b[0] for b in BAD_INPUTS])
def test_bad_and_hostile_input_is_a_value_error_naming_the_problem(what, document, message):
  with pytest.raises(ValueError) as raised:
    handwriting.read(document)
  assert message in str(raised.value), (what, str(raised.value))


def test_a_50_mb_document_is_refused_unparsed():
  with pytest.raises(ValueError, match=r"an InkML string is 50\.0 MB, more than a document "
                                      r"handed in may be \(4 MB\)"):
    handwriting.read(_ink(_trace("1 2, " * 10_000_000)))


def test_a_file_over_the_limit_is_refused_unread(tmp_path):
  path = tmp_path / "huge.inkml"
  with open(path, "wb") as out:
    out.truncate(50_000_000)  # sparse: 50 MB that nothing has to read
  with pytest.raises(ValueError, match=r"huge.inkml' is 50\.0 MB, more than a document handed "
                                      r"in may be \(4 MB\)"):
    handwriting.read(path)
  assert inkml.MAX_BYTES == handwriting.MAX_BYTES < 50_000_000


def test_a_document_at_the_limit_is_read():
  points = (inkml.MAX_BYTES - 200) // len("1 2, ")
  recording = handwriting.read(_ink(_trace(", ".join(["1 2"] * points))))
  assert recording.point_count == points
