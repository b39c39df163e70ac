"""A class's roster: one CSV row per run, read into checked rows.

The header names the columns: `id` and `task` always, then any of the
tasks' options that `robowriter run` has a flag for (`options.OPTIONS`:
`text`, `name`, `radius`, `pen`, `contact`, `pen_force`, ...; a flag's cell
says yes or no, `1`/`true`/`yes`/`y` or `0`/`false`/`no`/`n`) and `policy`
(MODULE:FUNCTION, or FILE.py:FUNCTION with FILE relative to the roster's
folder). An empty cell keeps the task's default. A header the batch does not
know is an error for the whole roster; a bad cell makes only its row bad: the
row keeps its error and the other rows still run.
"""

import csv
import dataclasses
import hashlib
import os
import re

from robowriter_dmc import checked
from robowriter_dmc import options as options_lib
from robowriter_dmc import suite

REQUIRED_COLUMNS = ("id", "task")
OPTION_COLUMNS = tuple(o.name for o in options_lib.OPTIONS if o.on_command_line)
COLUMNS = REQUIRED_COLUMNS + OPTION_COLUMNS + ("policy",)
# An id names a folder: letters (any script), digits, "_", "-" and "." inside.
_PLAIN_ID = re.compile(r"^\w[\w.-]{0,99}$")


@dataclasses.dataclass(frozen=True)
class Row:
  """One roster row.

  Attributes:
    line: its line in the CSV file (the header is line 1).
    id: the run's id, its folder's name.
    task: a task name.
    options: the non-empty option cells, by column.
    policy: "MODULE:FUNCTION" (a file path made absolute), or None.
    error: why the row cannot run, or None.
    rubric: the batch's `rubric.Rubric`, or None for the brief's limits.
  """
  line: int
  id: str
  task: str
  options: dict
  policy: str = None
  error: str = None
  rubric: object = None

  @property
  def text(self):
    """What the run writes, as the roster gives it ("" for a task's default).

    A drawing's or a recorded hand's is its file's name, or "an SVG
    drawing" or "an InkML recording" for the document itself.
    """
    for column, inline in (("svg", "an SVG drawing"), ("inkml", "an InkML recording")):
      document = self.options.get(column)
      if document:
        return inline if checked.is_inline_document(document) else os.path.basename(document)
    return self.options.get("text") or self.options.get("name") or ""

  def run_arguments(self):
    """The `robowriter run` arguments after TASK for this row's options and policy."""
    arguments = []
    for column, value in self.options.items():
      arguments += options_lib.BY_NAME[column].arguments(value)
    if self.policy:
      arguments += ["--policy", self.policy]
    if self.rubric:
      arguments += ["--rubric", self.rubric.path]
    return arguments

  def spec(self):
    """What decides the run's result: a finished run with the same spec is not redone.

    A policy file's contents are part of it (as a SHA-256), so a student's
    corrected controller is run again; so are the rubric's, so a changed
    rubric regrades, and a drawing's or a mesh's file's (`svg`, `mesh`), so a
    changed drawing or mesh is run again.
    """
    spec = dict(task=self.task, options=dict(sorted(self.options.items())), policy=self.policy,
                policy_sha256=_policy_digest(self.policy),
                rubric_sha256=self.rubric.sha256 if self.rubric else None)
    files = {f"{column}_sha256": _file_digest(value) for column, value in
             self.options.items() if _a_files_path(column, value)}
    return dict(spec, **files)  # a drawing's or a mesh's file, changed, is run again


def read(path):
  """The roster's rows, each checked.

  Args:
    path: the CSV file (UTF-8, a header row first).

  Returns:
    A list of `Row`, one per non-blank line, in file order.

  Raises:
    ValueError: the file is missing, empty, or its header lacks a required
      column or names one the batch does not know.
  """
  if not os.path.isfile(path):
    raise ValueError(f"no roster file at {path!r}")
  with open(path, newline="", encoding="utf-8-sig") as f:
    reader = csv.DictReader(f, skipinitialspace=True)
    header = [name.strip() for name in (reader.fieldnames or [])]
    missing = [c for c in REQUIRED_COLUMNS if c not in header]
    unknown = [c for c in header if c not in COLUMNS]
    if missing or unknown:
      raise ValueError(
          f"roster {path!r}: header {','.join(header) or '(empty)'} "
          + (f"lacks {', '.join(missing)}" if missing else f"has unknown column(s) {unknown}")
          + f"; the columns are {', '.join(REQUIRED_COLUMNS)} and any of "
          f"{', '.join(COLUMNS[len(REQUIRED_COLUMNS):])}")
    reader.fieldnames = header
    rows, seen = [], {}
    for record in reader:
      cells = {k: (v or "").strip() for k, v in record.items() if k is not None}
      if not any(cells.values()):
        continue
      extra = record.get(None)
      row = _row(reader.line_num, cells, os.path.dirname(os.path.abspath(path)),
                 "has more cells than the header" if extra else None)
      if row.error is None and row.id in seen:
        row = dataclasses.replace(row, error=f"id {row.id!r} repeats line {seen[row.id]}'s")
      seen.setdefault(row.id, row.line)
      rows.append(row)
  return rows


def check_id(run_id):
  """None if `run_id` is a plain folder name, else what is wrong with it."""
  if not run_id:
    return "the id is empty"
  if run_id in (".", "..") or not _PLAIN_ID.match(run_id):
    return (f"id {run_id!r} is not a plain name (letters, digits, '_', '-' and '.' inside, "
            "at most 100)")
  return None


def _policy_digest(policy):
  """The SHA-256 of a FILE.py:FUNCTION policy's file, or None (a module, or no file)."""
  path = (policy or "").rpartition(":")[0]
  return _file_digest(path) if path.endswith(".py") else None


def _a_files_path(column, value):
  """Whether a cell `value` of the option `column` is a file's path (not a document itself)."""
  option = options_lib.BY_NAME[column]
  return option.names_a_file and not (option.document and checked.is_inline_document(value))


def _file_digest(path):
  """The SHA-256 of the file at `path`, or None if there is none."""
  try:
    with open(path, "rb") as f:
      return hashlib.sha256(f.read()).hexdigest()
  except OSError:
    return None


def _row(line, cells, roster_folder, error):
  run_id, task = cells.get("id", ""), cells.get("task", "")
  options = {c: v for c, v in cells.items() if c in OPTION_COLUMNS and v}  # the header's order
  for column, value in options.items():  # a drawing's file, beside the roster as a policy's
    if _a_files_path(column, value):
      options[column] = os.path.join(roster_folder, value)
  policy = cells.get("policy") or None
  error = error or check_id(run_id)
  if error is None and task not in suite.ALL_TASKS:
    error = f"unknown task {task!r}; the tasks are {', '.join(suite.ALL_TASKS)}"
  for column, value in options.items():
    if error is None:
      try:
        options_lib.BY_NAME[column].from_text(value)
      except ValueError as bad:
        error = str(bad)
  if policy and error is None:
    module, _, function = policy.rpartition(":")
    if not module or not function:
      error = f"policy must be MODULE:FUNCTION or FILE.py:FUNCTION, got {policy!r}"
    elif module.endswith(".py"):
      policy = f"{os.path.join(roster_folder, module)}:{function}"
  return Row(line, run_id, task, options, policy, error)
