"""The package's floors: each module imports only its own floor and those below, in no circle.

The floors' ranks live here, and only here (`_FLOORS`): this test is all
that reads them. A new top-level module or sub-package fails
`test_every_module_has_a_floor` until it is given a rank there.

Imports are read from the source with `ast`, all of them: at the top of a
module, inside functions (a late import is still an import of that floor)
and under `if`/`try`. An edge goes to the module imported
(`from robowriter_dmc.grading import report` is an edge to
`robowriter_dmc.grading.report`, not to `robowriter_dmc.grading`). The
parent packages Python runs first are not edges: a package's `__init__`
importing its own modules is the usual way to publish them.
"""

import ast
import functools
import graphlib
import pathlib
import subprocess
import sys
import textwrap

import robowriter_dmc

# The floors, bottom up, by the first name under robowriter_dmc/.
_FLOORS = {
    "robots": 0,  # the UR5e's numbers (numpy)
    "checked": 0,  # the checks of one keyword's value (numpy)
    "planning": 1,  # text to a timed path on the surface (numpy, scipy)
    "control": 2,  # servo, pen kinematics, admittance, the external mode's policies
    "perception": 2,  # the camera model and the sheet finder
    "options": 3,  # the task options
    "settings": 3,  # the task options checked together
    "entities": 3,  # the Composer entities
    "dm_control_compat": 3,  # dm_control's private parts, behind one module
    "tasks": 4,  # the Composer tasks
    "suite": 5,  # the tagged registry and load()
    "runner": 5,  # the fast episode runner
    "robowriter_dmc": 5,  # the package itself: load() and ALL_TASKS, from the suite
    "rendering": 6,  # pictures, video, files, the live viewer
    "grading": 7,  # checks, reports, a class's batch
    "exercises": 7,  # the notebooks' checkers
    "cli": 8,  # the command line
}
# Floors that run with no simulator installed, and the packages they never import.
_SIMULATOR_FREE = ("robots", "planning")
_SIMULATORS = ("mujoco", "dm_control", "dm_env")

_PACKAGE_ROOT = pathlib.Path(robowriter_dmc.__file__).parent


def _modules(root):
  """{dotted module name: its source file} of every module of the package at `root`."""
  modules = {}
  for path in sorted(root.rglob("*.py")):
    parts = (root.name, *path.relative_to(root).with_suffix("").parts)
    modules[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path
  return modules


def _imports(name, path, modules):
  """{(dotted name imported, line)} of every import in the module `name`, at any depth.

  A name in the package resolves to the deepest module it names
  (`from a import b` is `a.b` when that is a module); names outside it stay
  as written.
  """
  found = set()
  package = name if path.name == "__init__.py" else name.rpartition(".")[0]
  for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), filename=str(path))):
    if isinstance(node, ast.Import):
      found.update((alias.name, node.lineno) for alias in node.names)
    elif isinstance(node, ast.ImportFrom):
      base = node.module or ""
      if node.level:  # relative: from the module's own package, `level - 1` up
        parts = package.split(".")
        base = ".".join(parts[:len(parts) - node.level + 1] + ([base] if base else []))
      for alias in node.names:
        submodule = f"{base}.{alias.name}"
        found.add((submodule if submodule in modules else base, node.lineno))
  return found


def _graph(root):
  """{module: {(module of the package it imports, line)}}, and {module: {(any import, line)}}."""
  modules = _modules(root)
  every = {name: _imports(name, path, modules) for name, path in modules.items()}
  inside = {name: {(target, line) for target, line in found if target in modules}
            for name, found in every.items()}
  return inside, every


def _floor(module):
  """The floor's name of a dotted module name: its first name under the package."""
  return module.split(".")[1] if "." in module else module


def _upward(graph, floors):
  """["a (floor 2) line 9 imports b (floor 5)"] of every import of a floor above the importer's."""
  return sorted(f"{name} (floor {floors[_floor(name)]}) line {line} imports {target} "
                f"(floor {floors[_floor(target)]})"
                for name, found in graph.items() for target, line in found
                if floors[_floor(target)] > floors[_floor(name)])


def _circle(graph):
  """One circle of imports, [a, b, ..., a], or None when there is none."""
  sorter = graphlib.TopologicalSorter({name: {target for target, _ in found}
                                       for name, found in graph.items()})
  try:
    sorter.prepare()
  except graphlib.CycleError as error:
    return error.args[1][::-1]  # graphlib gives it backwards: each imported by the next
  return None


@functools.lru_cache(maxsize=None)
def _package_graph():
  return _graph(_PACKAGE_ROOT)


def test_every_module_has_a_floor():
  inside, _ = _package_graph()
  unplaced = sorted(name for name in inside if _floor(name) not in _FLOORS)
  assert not unplaced, f"give these a floor in _FLOORS ({__file__}): {unplaced}"
  assert {_floor(name) for name in inside} == set(_FLOORS), "_FLOORS names a floor that is gone"


def test_no_module_imports_a_floor_above_its_own():
  inside, _ = _package_graph()
  upward = _upward(inside, _FLOORS)
  assert not upward, "imports that look up a floor:\n" + "\n".join(upward)


def test_modules_import_in_no_circle():
  inside, _ = _package_graph()
  circle = _circle(inside)
  assert circle is None, "modules that import in a circle: " + " -> ".join(circle)


def test_simulator_free_floors_import_no_simulator_anywhere():
  # Also where the subprocess below cannot see: imports inside functions.
  _, every = _package_graph()
  simulator = sorted(f"{name} line {line} imports {target}"
                     for name, found in every.items() if _floor(name) in _SIMULATOR_FREE
                     for target, line in found if target.split(".")[0] in _SIMULATORS)
  assert not simulator, "\n".join(simulator)


def test_planning_floor_imports_and_runs_with_no_simulator():
  script = textwrap.dedent(f"""
      import importlib
      import pkgutil
      import sys
      for blocked in {_SIMULATORS!r}:
        sys.modules[blocked] = None  # any import of them now fails
      import robowriter_dmc
      assert robowriter_dmc.ALL_TASKS == ()
      for floor in {_SIMULATOR_FREE!r}:
        package = importlib.import_module("robowriter_dmc." + floor)
        for module in pkgutil.walk_packages(package.__path__, package.__name__ + "."):
          importlib.import_module(module.name)
      from robowriter_dmc.planning import layout, plan, surfaces
      sphere = surfaces.Sphere.through((0, 0.35, 0.1))
      assert plan.plan_strokes(layout.layout_text("Li 李"), sphere)
      from robowriter_dmc.rendering import ink_trail  # a video's ink, higher up, is numpy too
      assert ink_trail.InkTrail().segments().shape == (0, 2, 3)
      from robowriter_dmc import exercises  # and so are the notebooks' checkers
      assert not exercises.check_minjerk(lambda tau: tau)
      print("ok")
  """)
  result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                          check=False)
  assert result.returncode == 0, result.stderr
  assert result.stdout.strip() == "ok"


def _write(root, files):
  for name, source in files.items():
    path = root / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(textwrap.dedent(source), encoding="utf-8")


def test_the_scan_finds_a_late_upward_import_and_its_circle(tmp_path):
  # The checks above pass on a scan that sees nothing; this one would not.
  root = tmp_path / "pkg"
  _write(root, {
      "__init__.py": "",
      "low/__init__.py": "",
      "low/a.py": """
          def late():
            from pkg import high  # inside a function, still an import
          """,
      "low/b.py": "from . import a\n",  # relative, and to a module
      "high.py": "from pkg.low.b import something\n",
  })
  inside, _ = _graph(root)
  assert inside["pkg.low.b"] == {("pkg.low.a", 1)}
  floors = {"pkg": 0, "low": 0, "high": 1}
  assert _upward(inside, floors) == ["pkg.low.a (floor 0) line 3 imports pkg.high (floor 1)"]
  circle = _circle(inside)  # graphlib may start it anywhere
  assert circle[0] == circle[-1] and sorted(circle[1:]) == ["pkg.high", "pkg.low.a", "pkg.low.b"]
  imports = {(name, target) for name, found in inside.items() for target, _ in found}
  assert all(step in imports for step in zip(circle, circle[1:]))
