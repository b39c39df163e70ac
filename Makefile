# Two commands do everything on a fresh Debian machine with python3:
#   make demo   set up, then write "Hello World, UR5e!" on the sphere; pictures land in out/
#   make test   set up, then run the whole test suite, notebooks included

PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
# Offscreen rendering through Mesa's EGL, on the CPU.
export MUJOCO_GL ?= egl
export PYOPENGL_PLATFORM ?= egl

.PHONY: setup fonts demo test bench student-notebooks clean

setup: $(STAMP) fonts

# Make Me a Hanzi's stroke data, fetched once into ~/.cache (outside the repo).
fonts: $(STAMP)
	$(BIN)/robowriter fonts fetch

$(STAMP): environment.txt pyproject.toml
	bash .ci/system-packages
	$(PYTHON) -m venv $(VENV)
	# Compiled up front (not --no-compile, 24 s quicker here): the sandboxed policies and the
	# batch's rows cannot write their own bytecode into the venv, and recompiled what they
	# imported in every process (make test 30 s slower).
	$(BIN)/pip install --quiet --disable-pip-version-check -r environment.txt
	$(BIN)/pip install --quiet --disable-pip-version-check --no-deps -e .
	touch $(STAMP)

demo: setup
	$(BIN)/robowriter run sphere_text --out out

# The lint first (seconds; its rules in pyproject.toml), then two workers (CI's two cores), a
# test file or notebook to each at a time: a file's tests share its fixtures and displays, and
# a notebook's cells run in order. The 25 slowest tests are listed at the end: what CI's time goes to.
test: setup
	$(BIN)/ruff check robowriter_dmc tests bench examples
	$(BIN)/python -m pytest -n 2 --dist loadfile tests notebooks --nbval-lax -p no:cacheprovider --durations=25

# The notebooks as students get them: solutions and outputs cleared (nbgrader's ClearSolutions).
student-notebooks: setup
	$(BIN)/python -m robowriter_dmc.exercises.student notebooks out/student

# The benchmarks (not timed tests): bench-only packages, then the tables of
# docs/motion.md, docs/control.md, docs/contact.md, docs/fonts.md, docs/drawings.md,
# docs/handwriting.md, docs/surfaces.md and README.md.
bench: setup
	$(BIN)/pip install --quiet --disable-pip-version-check -r bench/environment.txt
	$(BIN)/python bench/tasks.py
	$(BIN)/python bench/layout.py
	$(BIN)/python bench/motion.py
	$(BIN)/python bench/env_step.py
	$(BIN)/python bench/env_step_parts.py
	$(BIN)/python examples/jacobian_transpose_policy.py
	$(BIN)/python bench/long_text.py
	$(BIN)/python bench/export.py
	$(BIN)/python bench/physical.py
	$(BIN)/python bench/names_ocr.py
	$(BIN)/python bench/drawings.py
	$(BIN)/python bench/inkml_read.py
	$(BIN)/python bench/handwriting.py
	$(BIN)/python bench/surfaces.py

clean:
	rm -rf $(VENV) out .pytest_cache .hypothesis .ruff_cache
