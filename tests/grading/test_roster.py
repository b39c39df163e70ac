"""Reading a class's roster: the header is checked whole, each row on its own."""

import pytest

from robowriter_dmc.grading import roster


def _write(tmp_path, text):
  path = tmp_path / "class.csv"
  path.write_text(text, encoding="utf-8")
  return str(path)


def test_rows_keep_their_options_and_a_policy_file_is_found_beside_the_roster(tmp_path):
  rows = roster.read(_write(tmp_path, "id,task,text,height,wrap,policy\n"
                                      "ana,plane_text,Hi there,0.02,yes,mine.py:make\n"
                                      "\n"
                                      "bo,sphere_name,,,,\n"))
  assert [r.id for r in rows] == ["ana", "bo"] and all(r.error is None for r in rows)
  assert rows[0].options == {"text": "Hi there", "height": "0.02", "wrap": "yes"}
  assert rows[0].policy == f"{tmp_path / 'mine.py'}:make"
  assert rows[0].run_arguments() == ["--text", "Hi there", "--height", "0.02", "--wrap",
                                     "--policy", f"{tmp_path / 'mine.py'}:make"]
  assert rows[1].options == {} and rows[1].run_arguments() == [] and rows[1].line == 4


@pytest.mark.parametrize("header, message", [
    ("id,text", "lacks task"),
    ("task,text", "lacks id"),
    ("id,task,colour", r"unknown column\(s\) \['colour'\]"),
    ("", "lacks id, task"),
])
def test_a_header_the_batch_cannot_read_is_refused_before_anything_runs(tmp_path, header,
                                                                         message):
  with pytest.raises(ValueError, match=message):
    roster.read(_write(tmp_path, header + "\n"))


def test_a_missing_roster_is_a_value_error(tmp_path):
  with pytest.raises(ValueError, match="no roster file"):
    roster.read(str(tmp_path / "nope.csv"))


@pytest.mark.parametrize("cells, message", [
    (",plane_text,Hi", "the id is empty"),
    ("../up,plane_text,Hi", "not a plain name"),
    ("a/b,plane_text,Hi", "not a plain name"),
    ("..,plane_text,Hi", "not a plain name"),
    (".hidden,plane_text,Hi", "not a plain name"),
    ("x" * 101 + ",plane_text,Hi", "not a plain name"),
    ("ok,plane_txt,Hi", "unknown task 'plane_txt'"),
    ("ok,plane_text,Hi,tall", "height must be a number"),
    ("ok,plane_text,Hi,,maybe", "wrap must be one of"),
    ("ok,plane_text,Hi,,,nocolon", "policy must be MODULE:FUNCTION"),
    ("ok,plane_text,Hi,,,,extra", "more cells than the header"),
])
def test_a_bad_cell_makes_only_its_row_bad(tmp_path, cells, message):
  rows = roster.read(_write(tmp_path, "id,task,text,height,wrap,policy\n"
                                      f"{cells}\n"
                                      "good,plane_text,Hi,,,\n"))
  assert message in rows[0].error
  assert rows[1].id == "good" and rows[1].error is None


def test_an_id_that_repeats_is_a_bad_row_after_its_first(tmp_path):
  rows = roster.read(_write(tmp_path, "id,task\nmei,plane_name\nli,plane_name\nmei,sphere_name\n"))
  assert [r.error for r in rows[:2]] == [None, None]
  assert rows[2].error == "id 'mei' repeats line 2's"


def test_ids_may_be_in_any_script(tmp_path):
  rows = roster.read(_write(tmp_path, "id,task\n王小明,plane_name\nzoë-2.b,plane_name\n"))
  assert [r.error for r in rows] == [None, None]


def test_the_spec_changes_with_what_decides_the_result(tmp_path):
  first, same, other = roster.read(_write(
      tmp_path, "id,task,text\na,plane_text,Hi\nb,plane_text,Hi\nc,plane_text,Ho\n"))
  assert first.spec() == same.spec() != other.spec()


def test_the_spec_changes_when_the_policy_file_does(tmp_path):
  policy = tmp_path / "mine.py"
  policy.write_text("def make(env):\n  return None\n")
  path = _write(tmp_path, "id,task,policy\na,plane_text,mine.py:make\n")
  before = roster.read(path)[0].spec()
  assert roster.read(path)[0].spec() == before
  policy.write_text("def make(env):\n  return print\n")
  assert roster.read(path)[0].spec() != before


def test_a_drawings_file_is_found_beside_the_roster_and_drawn_again_when_it_changes(tmp_path):
  drawing = tmp_path / "art" / "house.svg"
  drawing.parent.mkdir()
  drawing.write_text("<svg/>")
  path = _write(tmp_path, "id,task,svg,width\nana,plane_drawing,art/house.svg,0.2\n"
                          'bo,sphere_drawing,"<svg><line x2=""1""/></svg>",\n')
  ana, bo = roster.read(path)
  assert ana.run_arguments() == ["--svg", str(drawing), "--width", "0.2"]
  assert bo.run_arguments() == ["--svg", '<svg><line x2="1"/></svg>']  # the SVG itself, kept
  assert (ana.text, bo.text) == ("house.svg", "an SVG drawing")  # the summary's and gallery's
  before = ana.spec()
  assert "svg_sha256" in before and "svg_sha256" not in bo.spec()
  drawing.write_text("<svg><circle r='1'/></svg>")
  assert roster.read(path)[0].spec() != before
  # A recorded hand's file, the same way.
  hand = tmp_path / "hand.inkml"
  hand.write_text("<ink/>")
  cara, dan = roster.read(_write(tmp_path, "id,task,inkml,timing\n"
                                           "cara,plane_handwriting,hand.inkml,recorded\n"
                                           "dan,sphere_handwriting,<ink/>,\n"))
  assert cara.run_arguments() == ["--inkml", str(hand), "--timing", "recorded"]
  assert (cara.text, dan.text) == ("hand.inkml", "an InkML recording")
  assert "inkml_sha256" in cara.spec() and "inkml_sha256" not in dan.spec()
  # A text row's spec is as it was: no document, no digest of one.
  assert set(roster.read(_write(tmp_path, "id,task\na,plane_text\n"))[0].spec()) == {
      "task", "options", "policy", "policy_sha256", "rubric_sha256"}


def test_the_physical_pen_has_its_columns(tmp_path):
  rows = roster.read(_write(tmp_path, "id,task,pen,contact,pen_force,locate\n"
                                      "ana,plane_name,brush,,,\n"
                                      "bo,plane_text,,yes,1.5,camera\n"
                                      "cy,plane_text,,yes,strong,\n"))
  assert rows[0].run_arguments() == ["--pen", "brush"]
  assert rows[1].run_arguments() == ["--contact", "--pen-force", "1.5", "--locate", "camera"]
  assert rows[0].error is None and rows[1].error is None
  assert "pen_force" in rows[2].error
