"""pyproject.toml declares every distribution that the package and its notebooks import.

The imports are read from the source (AST), so a module imported only on some
path (the live viewer's glfw, `--dask`'s distributed) counts too; each module
is mapped to the distributions that install it
(`importlib.metadata.packages_distributions`).
"""

import ast
import importlib.metadata
import json
import pathlib
import re
import sys

import tomllib

_ROOT = pathlib.Path(__file__).resolve().parents[1]
_PACKAGE = "robowriter_dmc"
_PYPROJECT = tomllib.loads((_ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
# Declared and used without an import statement, and why.
_USED_WITHOUT_IMPORT = {
    "imageio-ffmpeg": "imageio's ffmpeg plugin writes the MP4s with the ffmpeg in its wheel",
    "dask": "`robowriter batch --dask` runs the rows on a Dask cluster; distributed is its client",
    "rtree": "trimesh's ray and closest-point queries on a mesh surface build its R-tree",
}
_IMPORT_ERRORS = {"ImportError", "ModuleNotFoundError"}


def _dist(name):
  """A distribution's normalised name (PEP 503)."""
  return re.sub(r"[-_.]+", "-", name).lower()


def _requirement_name(requirement):
  return _dist(re.match(r"[A-Za-z0-9][A-Za-z0-9._-]*", requirement).group(0))


_CORE = {_requirement_name(r) for r in _PYPROJECT["dependencies"]}
_EXTRAS = {extra: {_requirement_name(r) for r in requirements}
           for extra, requirements in _PYPROJECT["optional-dependencies"].items()}
_DECLARED = _CORE.union(*_EXTRAS.values())
_DISTRIBUTIONS = {module: {_dist(d) for d in dists}
                  for module, dists in importlib.metadata.packages_distributions().items()}


def _module_name(path):
  parts = path.relative_to(_ROOT).with_suffix("").parts
  return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


_MODULES = {_module_name(p): p for p in sorted((_ROOT / _PACKAGE).rglob("*.py"))}


def _guards_import_errors(node):
  return any(isinstance(h.type, ast.Name) and h.type.id in _IMPORT_ERRORS
             or isinstance(h.type, ast.Tuple) and {getattr(e, "id", "") for e in h.type.elts}
             & _IMPORT_ERRORS for h in node.handlers)


def _imports(tree, eager_only=False):
  """(line, module) of each absolute import in `tree`; `eager_only`: those run at import time.

  An import inside a function runs later, and one in a `try` that catches
  ImportError is optional: neither is eager.
  """
  def walk(node):
    if eager_only and isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)):
      return
    if eager_only and isinstance(node, ast.Try) and _guards_import_errors(node):
      for child in node.handlers + node.orelse + node.finalbody:
        yield from walk(child)
      return
    if isinstance(node, ast.Import):
      for alias in node.names:
        yield node.lineno, alias.name
    elif isinstance(node, ast.ImportFrom) and node.level == 0:
      yield node.lineno, node.module
      for alias in node.names:  # `from pkg import module` imports the module
        yield node.lineno, f"{node.module}.{alias.name}"
    for child in ast.iter_child_nodes(node):
      yield from walk(child)
  return walk(tree)


def _tree(module):
  path = _MODULES[module]
  return ast.parse(path.read_text(encoding="utf-8"), str(path))


def _third_party(module):
  top = module.split(".")[0]
  return None if top == _PACKAGE or top in sys.stdlib_module_names else top


def _package_imports():
  """{third-party top-level module: ["robowriter_dmc/x.py:line", ...]}."""
  found = {}
  for module, path in _MODULES.items():
    for line, name in _imports(_tree(module)):
      top = _third_party(name)
      if top:
        found.setdefault(top, set()).add(f"{path.relative_to(_ROOT)}:{line}")
  return {top: sorted(where) for top, where in found.items()}


def _named_distributions():
  """Distributions the package reads by name (`importlib.metadata.distribution("kanjivg")`)."""
  names = set()
  for module in _MODULES:
    for node in ast.walk(_tree(module)):
      if (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)
          and node.func.attr in ("distribution", "version", "files")
          and node.args and isinstance(node.args[0], ast.Constant)):
        names.add(_dist(node.args[0].value))
  return names


def _notebook_imports():
  found = {}
  for path in sorted((_ROOT / "notebooks").glob("*.ipynb")):
    cells = json.loads(path.read_text(encoding="utf-8"))["cells"]
    source = "\n".join("".join(c["source"]) for c in cells if c["cell_type"] == "code")
    # The cells are Python: their import statements, without IPython's magics.
    code = "\n".join(line for line in source.splitlines()
                     if not line.lstrip().startswith(("%", "!")))
    for _, name in _imports(ast.parse(code)):
      top = _third_party(name)
      if top:
        found.setdefault(top, set()).add(path.name)
  return found


def _undeclared(imports, allowed):
  return {module: (sorted(_DISTRIBUTIONS.get(module, {"(not installed)"})), where)
          for module, where in imports.items() if not _DISTRIBUTIONS.get(module, set()) & allowed}


def test_every_import_of_the_package_is_a_declared_dependency():
  imports = _package_imports()
  assert {"dm_control", "mujoco", "numpy", "scipy", "skimage"} <= set(imports)  # the scan works
  assert not _undeclared(imports, _DECLARED), (
      "imported by robowriter_dmc but in no list of pyproject.toml's [project] "
      f"(module: (its distributions, where)): {_undeclared(imports, _DECLARED)}")


def _eager_closure(roots):
  """The package's modules that importing `roots` runs, each with the import chain to it."""
  chains = {root: [root] for root in roots}
  todo = list(roots)
  while todo:
    module = todo.pop()
    for _, name in _imports(_tree(module), eager_only=True):
      parts = name.split(".")
      for end in range(1, len(parts) + 1):  # `import a.b.c` runs a, a.b and a.b.c
        target = ".".join(parts[:end])
        if target in _MODULES and target not in chains:
          chains[target] = chains[module] + [target]
          todo.append(target)
  return chains


def test_import_robowriter_dmc_and_the_command_line_need_no_extra():
  scripts = [target.split(":")[0] for target in _PYPROJECT["scripts"].values()]
  chains = _eager_closure([_PACKAGE, *scripts])
  assert f"{_PACKAGE}.grading.batch" in chains  # the walk follows the CLI's imports
  extra_only = {}
  for module, chain in chains.items():
    for line, name in _imports(_tree(module), eager_only=True):
      top = _third_party(name)
      if top and top in _DISTRIBUTIONS and not _DISTRIBUTIONS[top] & _CORE:
        extra_only[f"{_MODULES[module].relative_to(_ROOT)}:{line} {top}"] = " -> ".join(chain)
  assert not extra_only, ("a module of no core dependency imported when robowriter_dmc or its CLI "
                          f"loads (import it where its feature runs): {extra_only}")


def test_the_teaching_extra_covers_what_the_notebooks_import():
  imports = _notebook_imports()
  assert "mediapy" in imports and "robowriter_dmc" not in imports
  missing = _undeclared(imports, _CORE | _EXTRAS["teaching"])
  assert not missing, ("the notebooks import these, in neither the dependencies nor the "
                       f"teaching extra (module: (its distributions, notebooks)): {missing}")


def test_every_declared_distribution_is_used_and_pinned():
  used = set(_named_distributions())
  for module in [*_package_imports(), *_notebook_imports()]:
    used |= _DISTRIBUTIONS.get(module, set())
  assert "kanjivg" in used  # read by name: its data, no code
  unused = _DECLARED - used - set(_USED_WITHOUT_IMPORT)
  assert not unused, f"declared in pyproject.toml, imported nowhere: {sorted(unused)}"
  assert set(_USED_WITHOUT_IMPORT) <= _DECLARED, "_USED_WITHOUT_IMPORT names undeclared ones"
  pinned = {_dist(line.split("==")[0]) for line in
            (_ROOT / "environment.txt").read_text(encoding="utf-8").splitlines()
            if "==" in line and not line.startswith("#")}
  assert not _DECLARED - pinned, (
      f"declared but not pinned in environment.txt: {sorted(_DECLARED - pinned)}")

