"""The notebooks' student versions: no solution survives, the checkers say "not implemented yet"."""

import pathlib

import nbclient
import nbformat
import pytest

from robowriter_dmc.exercises import checking
from robowriter_dmc.exercises import student

_NOTEBOOKS = pathlib.Path(__file__).resolve().parents[2] / "notebooks"


def _solution_lines(notebook):
  """The code lines between the solution markers, stripped, in every cell."""
  lines, inside = [], False
  for cell in notebook.cells:
    for line in cell.source.splitlines():
      if line.strip() == student.BEGIN:
        inside = True
      elif line.strip() == student.END:
        inside = False
      elif inside and line.strip():
        lines.append(line.strip())
  return lines


def _regions(notebook):
  """How many solution regions the notebook has."""
  return sum(cell.source.count(student.BEGIN) for cell in notebook.cells)


@pytest.fixture(scope="module")
def student_dir(tmp_path_factory):
  out = tmp_path_factory.mktemp("student")
  written = student.write_student_versions(str(_NOTEBOOKS), str(out))
  assert len(written) == len(list(_NOTEBOOKS.glob("*.ipynb")))
  return out


def test_no_solution_survives_and_no_output_shows(student_dir):
  with_exercises = 0
  for path in sorted(_NOTEBOOKS.glob("*.ipynb")):
    teacher = nbformat.read(path, as_version=4)
    pupil = nbformat.read(student_dir / path.name, as_version=4)
    solutions = _solution_lines(teacher)
    text = "\n".join(cell.source for cell in pupil.cells)
    assert student.BEGIN not in text and student.END not in text
    assert [line for line in solutions if line in text.splitlines() or f" {line}" in text] == []
    assert all(not cell.get("outputs") for cell in pupil.cells if cell.cell_type == "code")
    if solutions:
      with_exercises += 1
      assert text.count("raise NotImplementedError()") == _regions(teacher)
  assert with_exercises >= 1


def test_the_unfilled_exercises_run_and_say_not_implemented_yet(student_dir):
  """The imports and the exercise cells of each student notebook, run in a real kernel.

  One kernel for them all, its namespace cleared between notebooks (`%reset -f`): a kernel of
  its own for each cost 3 s a notebook, most of it starting up and importing the package.
  """
  pieces = []  # (notebook's name, its cells in the combined notebook, its checked cells)
  combined = nbformat.v4.new_notebook()
  for path in sorted(student_dir.glob("*.ipynb")):
    pupil = nbformat.read(path, as_version=4)
    headings = [i for i, cell in enumerate(pupil.cells)
                if cell.cell_type == "markdown" and cell.source.startswith("## Exercises")]
    if "raise NotImplementedError()" not in "".join(c.source for c in pupil.cells):
      continue
    assert headings, f"{path.name} has exercises but no '## Exercises' cell"
    code = [cell for cell in pupil.cells if cell.cell_type == "code"]
    exercises = [cell for cell in pupil.cells[headings[0]:] if cell.cell_type == "code"]
    cells = [nbformat.v4.new_code_cell("%reset -f"), code[0], *exercises]  # imports first
    start = len(combined.cells)
    combined.cells.extend(cells)
    checked = sum("exercises.check_" in cell.source for cell in exercises)
    pieces.append((path.name, slice(start, len(combined.cells)), checked))
  assert pieces
  nbclient.NotebookClient(combined, timeout=120, kernel_name="python3").execute()
  for name, cells, checked in pieces:
    outputs = [o for cell in combined.cells[cells] for o in cell.outputs]
    assert not [o for o in outputs if o.output_type == "error"], name
    shown = "\n".join(o.get("text", "") + o.get("data", {}).get("text/plain", "")
                      for o in outputs)
    assert checked and shown.count(checking.NOT_IMPLEMENTED) == checked, (name, shown)


def test_a_folder_without_notebooks_is_a_value_error(tmp_path):
  with pytest.raises(ValueError, match="no notebooks"):
    student.write_student_versions(str(tmp_path), str(tmp_path / "out"))
