"""Fuzzing: random texts, drawings and hands, random task_kwargs and random actions at every task.

The only outcomes allowed: a `ValueError` (the documented answer to bad input,
at `load` or at `step`), or an episode that runs to its end (finished,
faulted or time-limited). Anything else, any other exception, fails.
"""

import hypothesis
from hypothesis import strategies as st
import numpy as np

import robowriter_dmc
from robowriter_dmc.control import policies
from tests import inkmls
from tests import svgs

_JUNK = st.one_of(st.none(), st.booleans(), st.integers(-10, 10),
                  st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=5))
_SETTINGS = {
    "controller": st.sampled_from(["builtin", "external"]),
    "timing": st.sampled_from(["blended", "minjerk"]),
    "pen": st.sampled_from(["vertical", "normal"]),
    "font": st.sampled_from(["hershey:futural", "hershey:scripts"]),
    "height": st.floats(0.005, 0.06),
    "wrap": st.booleans(),
    "damping": st.floats(0.0, 0.5),
    "pen_speed": st.floats(0.05, 0.5),
    "radius": st.floats(0.85, 5.0),
    "convex": st.booleans(),
    "random": st.integers(0, 2**32 - 1),
}
# A short text: mostly of characters the fonts have, sometimes of anything at all.
_WRITABLE = st.text(st.sampled_from("AbZ09,.!? 李昂"), min_size=1, max_size=4)
_TEXT = st.one_of(_WRITABLE, _WRITABLE, _WRITABLE, st.text(max_size=4))
# A drawing: mostly a small one, sometimes junk or an SVG with nothing to draw.
_SVG = st.one_of(st.just(svgs.TINY), st.just(svgs.TINY), st.text(max_size=5),
                 st.text(max_size=5).map(lambda junk: f"<svg>{junk}</svg>"))
# A recorded hand: mostly two short lines, sometimes junk or InkML with nothing to write.
_INKML = st.one_of(st.just(inkmls.TWO_LINES), st.just(inkmls.TWO_LINES), st.text(max_size=5),
                   st.text(max_size=5).map(lambda junk: f"<ink>{junk}</ink>"))
_DRAWING_TASKS = tuple(t for t in robowriter_dmc.ALL_TASKS if t.endswith("_drawing"))
_HAND_TASKS = tuple(t for t in robowriter_dmc.ALL_TASKS if t.endswith("_handwriting"))
_LETTER_TASKS = tuple(t for t in robowriter_dmc.ALL_TASKS
                      if t not in _DRAWING_TASKS + _HAND_TASKS)
_ACTION = st.one_of(
    st.lists(st.floats(-10, 10), min_size=6, max_size=6).map(np.array),
    st.lists(st.floats(allow_nan=True, allow_infinity=True), min_size=6, max_size=6)
    .map(np.array),
    st.lists(st.floats(-1, 1), min_size=0, max_size=8).map(np.array),
    _JUNK)


@st.composite
def _task_kwargs(draw, tasks):
  task = draw(st.sampled_from(tasks))
  kwargs = {}
  if task.endswith("_text"):
    kwargs["text"] = draw(_TEXT)
  elif task.endswith("_drawing"):
    kwargs["svg"] = draw(_SVG)
  elif task.endswith("_handwriting"):
    kwargs.update(inkml=draw(_INKML), timing=draw(st.sampled_from(["blended", "recorded"])))
  else:
    kwargs.update(name=draw(_TEXT), pinyin=draw(_TEXT), student_id=draw(_TEXT))
  kwargs["controller"] = draw(_SETTINGS["controller"])  # both modes, every run
  keys = sorted(k for k in _SETTINGS if (task.startswith("sphere") or k not in ("radius", "convex"))
                and not (task in _DRAWING_TASKS + _HAND_TASKS and k in ("font", "wrap"))
                and not (task in _HAND_TASKS and k == "timing"))  # letters' only; drawn above
  for key in draw(st.sets(st.sampled_from(keys), max_size=4)):
    junk = draw(st.integers(0, 3)) == 0
    kwargs[key] = draw(_JUNK if junk else _SETTINGS[key])
  return task, kwargs


_FUZZ = dict(deadline=None, database=None, suppress_health_check=[hypothesis.HealthCheck.too_slow])


@hypothesis.seed(20261213)  # the same examples in every run: CI is repeatable
@hypothesis.settings(max_examples=40, **_FUZZ)
@hypothesis.given(_task_kwargs(_LETTER_TASKS), st.lists(_ACTION, max_size=30))
def test_any_input_ends_in_a_value_error_or_a_whole_episode(task_and_kwargs, actions):
  _load_and_run(*task_and_kwargs, actions)


@hypothesis.seed(20261219)
@hypothesis.settings(max_examples=15, **_FUZZ)  # fewer: the bad SVGs themselves are test_svg's
@hypothesis.given(_task_kwargs(_DRAWING_TASKS), st.lists(_ACTION, max_size=30))
def test_any_drawing_input_ends_in_a_value_error_or_a_whole_episode(task_and_kwargs, actions):
  _load_and_run(*task_and_kwargs, actions)


@hypothesis.seed(20261222)
@hypothesis.settings(max_examples=8, **_FUZZ)  # fewer: the bad InkML itself is test_inkml's
@hypothesis.given(_task_kwargs(_HAND_TASKS), st.lists(_ACTION, max_size=30))
def test_any_hand_input_ends_in_a_value_error_or_a_whole_episode(task_and_kwargs, actions):
  _load_and_run(*task_and_kwargs, actions)


# The bottle's own options, on a task of each family that writes letters.
_BOTTLE = {
    "radius": st.floats(0.02, 0.2),
    "axis": st.sampled_from(["x", "y"]),
    "length": st.floats(0.05, 0.4),
    "convex": st.booleans(),
    "contact": st.booleans(),
}


@st.composite
def _bottle_kwargs(draw):
  task, kwargs = draw(_task_kwargs(("plane_text", "sphere_name")))
  kwargs["surface"] = "cylinder"
  for key in draw(st.sets(st.sampled_from(sorted(_BOTTLE)), max_size=3)):
    kwargs[key] = draw(_JUNK if draw(st.integers(0, 3)) == 0 else _BOTTLE[key])
  return task, kwargs


@hypothesis.seed(20261223)
@hypothesis.settings(max_examples=8, **_FUZZ)
@hypothesis.given(_bottle_kwargs(), st.lists(_ACTION, max_size=30))
def test_any_input_on_the_bottle_ends_in_a_value_error_or_a_whole_episode(task_and_kwargs,
                                                                          actions):
  _load_and_run(*task_and_kwargs, actions)


def _load_and_run(task, kwargs, actions):
  """Loads the task, steps the actions, follows the plan to the end: a ValueError or an end."""
  try:
    env = robowriter_dmc.load(task, task_kwargs=kwargs)
  except ValueError as error:
    assert str(error)
    hypothesis.event("refused at load")
    return
  hypothesis.event(f"episode: {task}, {env.task.controller}")
  timestep = env.reset()
  for action in actions:
    try:
      timestep = env.step(action)
    except ValueError as error:
      assert str(error)
      hypothesis.event("an action refused")
    if timestep.last():
      return
  # Then follow the plan to the end: the built-in controller recovers, or a fault ends it.
  follow = (policies.builtin(env) if env.task.controller == "external" else
            lambda _: np.zeros(6))
  while not timestep.last():
    timestep = env.step(follow(timestep))
  hypothesis.event("ended by a fault" if env.task.fault else "ran to its end")
  # No time_limit among the kwargs: the default, what the plan needs (tests/test_suite.py).
  assert env.physics.time() <= env.task.minimum_time_limit_s() + 0.002
