"""The table of task options: one entry gives the check, the help, the flags, the roster column."""

import argparse
import dataclasses

import pytest

import robowriter_dmc
from robowriter_dmc import checked
from robowriter_dmc import cli
from robowriter_dmc import options
from robowriter_dmc import settings
from robowriter_dmc import suite
from robowriter_dmc.grading import roster

# A value each kind of option takes on the command line, and what the task then holds.
_WORDS = {options.FLAG: None, options.NUMBER: "0.03", options.TEXT: "Hi", options.NUMBERS:
          "0.01,0,0,0", options.MESH: "vase.stl"}


def test_every_option_fills_one_settings_field_and_every_field_has_its_option():
  fields = {f.name for f in dataclasses.fields(settings.TaskSettings)} - {"timing_params"}
  named = [o.field or o.name for o in options.OPTIONS if not o.timing]
  assert sorted(named) == sorted(fields)


@pytest.mark.parametrize("task_name", suite.ALL_TASKS)
def test_a_task_is_checked_into_the_tables_defaults(task_name):
  settings = robowriter_dmc.load(task_name, task_kwargs={"text": "Hi"} if "text" in task_name
                                 else {}).task.settings
  tags = set(task_name.split("_"))
  surface = "sphere" if "sphere" in tags else "plane"
  # The options of another surface stay None; the task's own surface fills in its defaults.
  own = options.SURFACE_DEFAULTS.get(surface, {})
  assert settings.surface == surface
  for option in options.OPTIONS:
    field = option.field or option.name
    if option.timing or field == "surface":
      continue
    value = getattr(settings, field)
    if option.takes(tags):
      expected = "Hi" if option.name == "text" else own.get(field, option.default)
      assert value == expected, option.name
    else:
      assert value is None, option.name
  assert settings.timing_params == {}


@pytest.mark.parametrize("task_name,option", [("plane_text", "inkml"), ("sphere_text", "locate"),
                                              ("plane_text", "name"), ("plane_name", "text")])
def test_an_option_of_other_tasks_names_the_tasks_that_take_it(task_name, option):
  with pytest.raises(ValueError) as error:
    settings.check(task_name, tuple(task_name.split("_")), {option: None})
  message = str(error.value)
  assert f"unknown task_kwargs ['{option}'] for {task_name}" in message
  assert f"{option} ({'/'.join(options.BY_NAME[option].tasks)} tasks)" in message


def test_the_help_lists_what_each_task_takes_and_no_more():
  plane, sphere = options.help_text(("plane", "text")), options.help_text(("sphere", "name"))
  assert "locate (" in plane and "locate (" not in sphere
  assert "surface ('plane' | 'sphere' | 'cylinder' | 'mesh')" in plane and "surface (" in sphere
  assert "the sphere's or the cylinder's radius (default 1.3 m, at least 0.85" in sphere
  assert "radius (" in plane and "axis (" in plane  # surface="cylinder" on any task
  assert "pen_force (in [0.2, 1.8] N, default 1.0)" in plane
  assert options.help_text(("sphere", "text")) in suite.sphere_text.__doc__.replace("\n  ", "\n")


@pytest.mark.parametrize("verb", ["run", "view"])
def test_run_and_view_have_a_flag_for_every_option(verb, capsys):
  with pytest.raises(SystemExit):
    cli.main([verb, "--help"])
  text = capsys.readouterr().out
  for option in options.OPTIONS:
    assert (option.flag in text) == option.on_command_line, option.name


def _parsed(arguments):
  parser = argparse.ArgumentParser()
  options.add_arguments(parser)
  return options.task_kwargs(parser.parse_args(arguments))


def test_each_flag_reaches_the_task_as_its_option_checks_it():
  for option in options.OPTIONS:
    if not option.on_command_line:
      continue
    if option.kind == options.CHOICE:
      word = option.choices[-1]
    else:
      word = _WORDS[option.kind]
    kwargs = _parsed([option.flag] + ([] if word is None else [word]))
    expected = True if word is None else option.from_text(word)
    assert kwargs == {option.name: expected}, option.name
  assert _parsed([]) == {}  # a flag not given leaves the task's default


def test_every_option_is_a_roster_column_and_a_cell_runs_as_its_flag(tmp_path):
  assert roster.OPTION_COLUMNS == tuple(o.name for o in options.OPTIONS if o.on_command_line)
  columns = [o for o in options.OPTIONS if o.on_command_line]
  cells = [("yes" if o.kind == options.FLAG else o.choices[0] if o.kind == options.CHOICE
            else _WORDS[o.kind]) for o in columns]
  path = tmp_path / "class.csv"
  header = ",".join(["id", "task"] + [o.name for o in columns])
  path.write_text(f"{header}\nana,plane_text," + ",".join(f'"{c}"' for c in cells) + "\n")
  (row,) = roster.read(str(path))
  assert row.error is None
  # The cells, passed to `robowriter run` as the roster passes them, are the options they spell
  # (a document's file, beside the roster as a policy's file is).
  assert _parsed(row.run_arguments()) == {
      o.name: str(tmp_path / c) if o.names_a_file else o.from_text(c)
      for o, c in zip(columns, cells)}


def test_a_flag_says_false_too_on_the_command_line_and_in_a_roster(tmp_path):
  # A cylinder is written outside by default: its inside takes --no-convex, and a roster's
  # "no" must reach the task as False, not be left to that default.
  assert _parsed(["--no-convex"]) == {"convex": False}
  assert _parsed(["--convex"]) == {"convex": True}
  path = tmp_path / "class.csv"
  path.write_text("id,task,surface,convex,wrap\nana,plane_text,cylinder,no,yes\n")
  (row,) = roster.read(str(path))
  assert _parsed(row.run_arguments()) == {"surface": "cylinder", "convex": False, "wrap": True}


def test_a_bad_cell_makes_its_row_bad_in_the_options_words(tmp_path):
  path = tmp_path / "class.csv"
  path.write_text("id,task,pen_speed,wrap,surface_offset\n"
                  "ana,plane_text,fast,,\nbo,plane_text,,maybe,\ncy,plane_text,,,1;2\n")
  ana, bo, cy = roster.read(str(path))
  assert ana.error == "pen_speed must be a number, got 'fast'"
  assert bo.error.startswith("wrap must be one of 1/true/yes/y/0/false/no/n")
  assert "--surface-offset takes numbers separated by commas" in cy.error


def test_a_documents_file_is_inlined_for_a_mirror_and_the_document_itself_kept(tmp_path):
  drawing = tmp_path / "drawing.svg"
  drawing.write_text("<svg>é</svg>", encoding="utf-8")
  kwargs = {"svg": str(drawing), "text": str(drawing), "height": 0.02}
  assert options.inlined(kwargs) == dict(kwargs, svg="<svg>é</svg>")  # text is no document
  assert options.inlined({"svg": "<svg/>"}) == {"svg": "<svg/>"}
  hand = tmp_path / "hand.inkml"
  hand.write_text("<ink/>")
  assert options.inlined({"inkml": hand}) == {"inkml": "<ink/>"}  # a Path, as a path
  # Any encoding: the mirror reads the very bytes the grader read.
  drawing.write_bytes('<?xml version="1.0" encoding="latin-1"?><svg>é</svg>'.encode("latin-1"))
  mirrored = options.inlined(kwargs)["svg"]
  assert checked.document("svg", mirrored)[0] == drawing.read_bytes()
  with pytest.raises(ValueError, match="has what is not text"):
    checked.document("svg", "<svg>\ud800</svg>")
