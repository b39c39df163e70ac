"""An SVG read into pen paths: every shape with its transforms, only strokes, bad input refused."""

import logging

import numpy as np
import pytest

from robowriter_dmc.planning import drawing as drawing_lib
from robowriter_dmc.planning import layout
from robowriter_dmc.planning import svg as svg_lib
from tests import svgs

# Every kind of shape vpype reads, each moved by a transform, inside a frame as large as the page
# (so the drawn box is the page, 100 by 50: at height_m=0.05 a unit is a millimetre).
_SHAPES = svgs.svg(
    '<g fill="none" stroke="black">'
    '<rect x="0" y="0" width="100" height="50"/>'
    '<circle cx="20" cy="25" r="8" transform="translate(5 0)"/>'
    '<ellipse cx="0" cy="0" rx="6" ry="3" transform="translate(50 25) rotate(90)"/>'
    '<line x1="0" y1="0" x2="10" y2="0" transform="matrix(0 1 -1 0 70 10)"/>'
    '<polyline points="80,10 90,10 90,20" transform="scale(0.5)"/>'
    '<polygon points="80,30 95,30 87.5,45"/>'
    '<path d="M 5 45 Q 15 35 25 45"/>'
    '<rect x="30" y="5" width="10" height="8" rx="2"/>'
    '<circle cx="60" cy="40" r="3" fill="red" stroke="none"/>'  # a fill only: not drawn
    '<circle cx="60" cy="10" r="2" fill="yellow"/>'  # filled and stroked: its outline is
    '</g>')


def _units(drawing):
  """The file-order strokes back in the SVG's units (y down), one (N, 2) array each."""
  placement = drawing.placement
  flip = np.array([1.0, -1.0])
  return [placement.origin + (line - placement.centre_m) * flip / placement.scale_m
          for line in drawing_lib.polylines_of(drawing.file_order)]


def test_every_shape_vpype_reads_is_a_pen_path_with_its_transforms():
  drawing = svg_lib.read(_SHAPES, height_m=0.05)
  x0, y0, x1, y1 = layout.WritingArea().usable()
  assert drawing.placement.scale_m == pytest.approx(1e-3)  # a unit is a millimetre
  np.testing.assert_allclose(drawing.placement.centre_m, [(x0 + x1) / 2, (y0 + y1) / 2])
  frame, circle, ellipse, line, polyline, polygon, curve, rounded, outline = _units(drawing)
  np.testing.assert_allclose(frame.min(axis=0), [0, 0], atol=1e-9)
  np.testing.assert_allclose(frame.max(axis=0), [100, 50], atol=1e-9)
  np.testing.assert_allclose(np.linalg.norm(circle - [25, 25], axis=1), 8, atol=1e-6)
  turned = (ellipse - [50, 25]) / [3, 6]  # rotated a quarter turn: 3 across, 6 down
  np.testing.assert_allclose(np.linalg.norm(turned, axis=1), 1, atol=1e-6)
  np.testing.assert_allclose(line[[0, -1]], [[70, 10], [70, 20]], atol=1e-9)
  np.testing.assert_allclose(polyline, [[40, 5], [45, 5], [45, 10]], atol=1e-9)
  np.testing.assert_allclose(polygon[[0, -1]], [[80, 30], [80, 30]], atol=1e-9)  # closed
  t = (curve[:, 0] - 5) / 20  # the quadratic's x is linear in t: y = 45 - 20 t (1 - t)
  np.testing.assert_allclose(curve[:, 1], 45 - 20 * t * (1 - t), atol=1e-6)
  np.testing.assert_allclose(rounded.min(axis=0), [30, 5], atol=1e-6)
  np.testing.assert_allclose(rounded.max(axis=0), [40, 13], atol=1e-6)
  np.testing.assert_allclose(np.linalg.norm(outline - [60, 10], axis=1), 2, atol=1e-6)
  # Curves are cut into chords of 0.5 mm at the drawn size (vpype: ceil(length / 0.5 mm) points).
  chords = np.linalg.norm(np.diff(circle, axis=0), axis=1)
  assert chords.max() <= 0.5 * (1 + 1 / (len(chords) - 1)) and chords.min() > 0.45


def test_a_shape_is_drawn_when_its_stroke_is_set_however_it_is_set():
  drawn = svg_lib.read(svgs.svg(
      '<style>.ink { stroke: blue }</style>'
      '<g stroke="black"><line x1="0" y1="0" x2="100" y2="0"/>'
      '<line x1="0" y1="10" x2="100" y2="10" stroke="none"/></g>'
      '<line x1="0" y1="20" x2="100" y2="20" class="ink"/>'
      '<line x1="0" y1="30" x2="100" y2="30" style="stroke: red"/>'
      '<line x1="0" y1="40" x2="100" y2="40"/>'  # SVG's default stroke: none
      '<line x1="0" y1="45" x2="100" y2="45" stroke="black" visibility="hidden"/>'
      '<line x1="0" y1="50" x2="100" y2="50" stroke="black" display="none"/>'), height_m=0.03)
  assert sorted(round(v) for v in (y[0, 1] for y in _units(drawn))) == [0, 20, 30]


def test_it_is_as_large_as_fits_unless_a_size_is_given():
  usable = layout.WritingArea().usable()
  room = (usable[2] - usable[0], usable[3] - usable[1])
  tall = svgs.svg('<circle cx="50" cy="50" r="50" stroke="black"/>', "0 0 100 100")
  wide = svgs.svg('<rect width="100" height="10" stroke="black"/>', "0 0 100 10")
  assert svg_lib.read(tall).placement.height_m == pytest.approx(room[1])
  assert svg_lib.read(wide).placement.width_m == pytest.approx(room[0])
  assert svg_lib.read(wide, height_m=0.01).placement.width_m == pytest.approx(0.1)
  assert svg_lib.read(tall, width_m=0.05).placement.height_m == pytest.approx(0.05)


def test_the_same_svg_reads_the_same_and_leaves_numpy_and_logging_as_they_were():
  np.random.seed(3)
  expected = np.random.rand()
  np.random.seed(3)
  root = logging.getLogger()
  level = root.level
  root.setLevel(logging.DEBUG)
  try:
    first = svg_lib.read(svg_lib.DEFAULT_PATH)
    assert root.level == logging.DEBUG  # vpype's command line sets it: put back
  finally:
    root.setLevel(level)
  assert np.random.rand() == expected  # vpype's reloop draws from it: restored after
  second = svg_lib.read(svg_lib.DEFAULT_PATH)
  for a, b in zip(first.layout.strokes, second.layout.strokes, strict=True):
    np.testing.assert_array_equal(np.concatenate(a.segments), np.concatenate(b.segments))


_NS = 'xmlns="http://www.w3.org/2000/svg"'
_LINE = '<line x1="0" y1="0" x2="10" y2="10" stroke="black"/>'
_LAUGHS = "".join(f'<!ENTITY l{i} "' + f"&l{i - 1};" * 10 + '">' for i in range(1, 10))
_USES = "".join(f'<g id="g{i}">' + f'<use href="#g{i - 1}"/>' * 10 + "</g>" for i in range(1, 6))
_BAD = {
    "no such file": ("no/such.svg", {}, "no such file"),
    "not a document": (42, {}, "svg takes a file's path or the SVG itself"),
    "not XML": ("<svg><g></svg>", {}, "not well-formed XML"),
    "not SVG": ("<html><body/></html>", {}, "XML but not SVG: its root element is <html>"),
    "empty": (f"<svg {_NS}/>", {}, "nothing to draw: it has no paths"),
    "text only": (f"<svg {_NS}><text>Hi</text></svg>", {}, "text and images are not drawn"),
    "fills only": (svgs.svg('<rect width="5" height="5" fill="black"/>'), {},
                   "have no stroke, only fills, and fills are not hatched"),
    "malformed sizes": (svgs.svg('<circle cx="a" r="zz" stroke="black"/>'), {},
                        "have no size, or malformed values"),
    "a point": (svgs.svg('<path d="M 5 5 L 5 5" stroke="black"/>'), {}, "a single point"),
    "too many segments": (svgs.svg('<path stroke="black" d="M 0 0 ' + " L 1 1 L 0 0" * 10001
                                   + '"/>'), {}, "more than the 20000 a drawing may have"),
    "too many once cut": (svgs.svg('<circle cx="50" cy="25" r="25" stroke="black"/>' * 40), {},
                          "with its curves cut every 0.5 mm"),
    "too flat to fit": (svgs.svg('<line x1="0" y1="0" x2="100" y2="0.05" stroke="black"/>'), {},
                        "fits the area only 0.48 mm tall, below the smallest"),
    "too flat at its width": (svgs.svg(_LINE, "0 0 10 10"), {"width_m": 0.004},
                              "at width=0.004 m is 4.00 mm tall, below the smallest"),
    "too large": (svgs.svg(_LINE, "0 0 10 10"), {"height_m": 0.4},
                  "the largest height that fits is 0.3600 m"),
    "both sizes": (svgs.svg(_LINE), {"height_m": 0.05, "width_m": 0.05}, "not both"),
    "a flat line sized by its height": (
        svgs.svg('<line x1="0" y1="5" x2="10" y2="5" stroke="black"/>'), {"height_m": 0.05},
        "the drawing has no height (it is a flat line)"),
    "off the page": (svgs.svg('<circle cx="300" cy="25" r="10" stroke="black"/>'), {},
                     "a <circle> lies off the page once its transforms are applied: it spans "
                     "x 290% to 310%"),
    "moved off the page": (svgs.svg('<g transform="translate(0 60)">' + _LINE + "</g>"), {},
                           "a <line> lies off the page"),
    "a use of uses": (svgs.svg(f'<defs><g id="g0">{_LINE}</g>{_USES}</defs><use href="#g5"/>'),
                      {}, "more than 10000 elements with each <use> counted"),
    "a use of itself": (svgs.svg(f'<g id="a">{_LINE}<use href="#a"/></g>'), {},
                        "it would copy itself forever"),
    "entity bomb": (f'<!DOCTYPE svg [<!ENTITY l0 "lol">{_LAUGHS}]><svg {_NS}>&l9;</svg>', {},
                    "refused as unsafe XML: EntitiesForbidden"),
    "50 MB": (f"<svg {_NS}>" + " " * 50_000_000 + "</svg>", {}, "50.0 MB, more than"),
}


@pytest.mark.parametrize("case", list(_BAD))
def test_bad_input_is_a_value_error_that_names_the_problem(case):
  svg, kwargs, words = _BAD[case]
  with pytest.raises(ValueError) as error:
    svg_lib.read(svg, **kwargs)
  assert words in str(error.value)


def test_the_same_shape_moved_back_onto_the_page_by_its_transform_is_drawn():
  drawn = svg_lib.read(svgs.svg('<g transform="translate(-250 0)"><circle cx="300" cy="25" '
                                'r="10" stroke="black"/></g>'), height_m=0.02)
  assert len(drawn.layout.strokes) == 1


def test_an_external_entity_or_a_large_file_is_refused_unread(tmp_path):
  secret = tmp_path / "secret.txt"
  secret.write_text("the grader's secret")
  for declaration in (f'<!ENTITY x SYSTEM "file://{secret}">',
                      f'<!ENTITY % x SYSTEM "file://{secret}"> %x;'):
    with pytest.raises(ValueError) as error:
      svg_lib.read(f"<!DOCTYPE svg [{declaration}]><svg {_NS}>{_LINE}</svg>")
    assert "refused as unsafe XML" in str(error.value)
    assert "the grader's secret" not in str(error.value)  # named, never read
  large = tmp_path / "large.svg"
  with open(large, "wb") as f:
    f.truncate(50_000_000)  # sparse: 50 MB on paper, none on disc, nothing read
  with pytest.raises(ValueError, match=r"large.svg' is 50.0 MB, more than"):
    svg_lib.read(str(large))
  # A DOCTYPE naming SVG 1.1's DTD, with no entities, is only an old habit: it reads.
  doctype = ('<!DOCTYPE svg PUBLIC "-//W3C//DTD SVG 1.1//EN" '
             '"http://www.w3.org/Graphics/SVG/1.1/DTD/svg11.dtd">')
  assert svg_lib.read(doctype + svgs.svg(_LINE, "0 0 10 10")).layout.strokes
