"""Loading the tasks: the registry, dm_control.suite, specs and bad input."""

from dm_control import suite as dm_suite
import numpy as np
import pytest

import robowriter_dmc
from robowriter_dmc import dm_control_compat
from robowriter_dmc import suite

_TASKS = ("plane_name", "plane_text", "plane_drawing", "plane_handwriting", "sphere_name",
          "sphere_text", "sphere_drawing", "sphere_handwriting")


def test_the_eight_tasks_are_registered():
  assert set(robowriter_dmc.ALL_TASKS) == set(_TASKS)
  assert set(dm_suite.TASKS_BY_DOMAIN["robowriter"]) == set(_TASKS)
  assert {("robowriter", t) for t in _TASKS} <= set(dm_suite.ALL_TASKS)
  assert set(suite.SUITE.tagged("sphere")) == {"sphere_name", "sphere_text", "sphere_drawing",
                                               "sphere_handwriting"}
  assert set(suite.SUITE.tagged("drawing")) == {"plane_drawing", "sphere_drawing"}
  assert set(suite.SUITE.tagged("handwriting")) == {"plane_handwriting", "sphere_handwriting"}


def test_dm_control_suite_loads_a_task_with_kwargs():
  env = dm_suite.load("robowriter", "sphere_text", task_kwargs={"text": "Hi", "convex": True})
  assert env.task.text == "Hi" and env.task.surface.convex


@pytest.mark.parametrize("task_name", _TASKS)
def test_specs_match_observations(task_name):
  env = robowriter_dmc.load(task_name, task_kwargs={"text": "Hi"} if "text" in task_name else {})
  timestep = env.reset()
  spec = env.observation_spec()
  assert set(spec) == {"joint_pos", "joint_vel", "pen_tip_pos", "pen_target_pos",
                       "pen_target_vel", "pen_target_axis", "pen_down", "progress"}
  for _ in range(3):
    for name, value in timestep.observation.items():
      spec[name].validate(value)
    timestep = env.step(np.zeros(env.action_spec().shape))
  action_spec = env.action_spec()
  assert action_spec.shape == (6,)
  np.testing.assert_array_equal(action_spec.minimum, np.full(6, -0.05))
  np.testing.assert_array_equal(action_spec.maximum, np.full(6, 0.05))
  assert action_spec.name.split("\t") == ["shoulder_pan", "shoulder_lift", "elbow", "wrist_1",
                                          "wrist_2", "wrist_3"]
  assert timestep.observation["joint_pos"].shape == (6,)
  assert timestep.observation["pen_down"].shape == (1,)


@pytest.mark.parametrize("task_name", ["plane_text", "sphere_text"])
def test_scene_has_named_cameras_and_every_element_named(task_name):
  env = robowriter_dmc.load(task_name, task_kwargs={"text": "Hi"})
  model = env.physics.model
  names = {model.id2name(i, "camera") for i in range(model.ncam)}
  assert {"top_down", "overview"} <= names
  for kind, count in (("body", model.nbody), ("geom", model.ngeom), ("joint", model.njnt),
                      ("site", model.nsite), ("actuator", model.nu), ("camera", model.ncam),
                      ("light", model.nlight), ("material", model.nmat),
                      ("texture", model.ntex), ("mesh", model.nmesh)):
    for i in range(1 if kind == "body" else 0, count):  # body 0 is the world
      assert model.id2name(i, kind), f"unnamed {kind} {i}"


def test_an_unknown_task_lists_the_tasks():
  with pytest.raises(ValueError) as error:
    robowriter_dmc.load("plane_poem")
  assert "plane_poem" in str(error.value)
  assert all(name in str(error.value) for name in _TASKS)


@pytest.mark.parametrize("text", ["", "  \n "])
def test_empty_text_is_refused(text):
  with pytest.raises(ValueError, match="non-empty"):
    robowriter_dmc.load("plane_text", task_kwargs={"text": text})


def test_a_character_no_font_has_is_named_with_what_is_supported():
  with pytest.raises(ValueError) as error:
    robowriter_dmc.load("sphere_text", task_kwargs={"text": "Hi ☃"})
  assert "'☃'" in str(error.value) and "supported" in str(error.value)
  assert "ABC" in str(error.value)  # the grid font's characters are listed


def test_bad_settings_are_refused_before_anything_runs():
  with pytest.raises(ValueError, match="timing must be one of"):
    robowriter_dmc.load("plane_text", task_kwargs={"timing": "fast"})
  with pytest.raises(ValueError, match="time_limit"):
    robowriter_dmc.load("plane_text", task_kwargs={"time_limit": 5.0})
  with pytest.raises(ValueError, match="radius"):
    robowriter_dmc.load("sphere_text", task_kwargs={"radius": 0.2})
  with pytest.raises(ValueError, match="nothing to write"):
    robowriter_dmc.load("plane_name", task_kwargs={"name": "", "pinyin": "", "student_id": ""})


_NAN, _INF = float("nan"), float("inf")
# (task, task_kwargs, words the message must hold: the parameter, the value, what is accepted)
_BAD_KWARGS = [
    ("sphere_text", {"convex": "no"}, ["convex", "'no'", "True or False"]),
    ("plane_text", {"wrap": 1}, ["wrap", "1", "True or False"]),
    ("plane_text", {"font": 3}, ["font", "3", "font name"]),
    ("plane_text", {"font": "hershey:nope"}, ["hershey:nope", "hershey:futural"]),
    ("plane_text", {"height": "big"}, ["height", "'big'", "number"]),
    ("plane_text", {"height": _NAN}, ["height", "nan", "finite"]),
    ("plane_text", {"height": -0.01}, ["height", "-0.01", "[0.005, 0.5]"]),
    ("plane_text", {"height": 0.003}, ["height", "0.003", "[0.005, 0.5]"]),
    ("plane_text", {"text": "x" * 3000}, ["3000 characters", "5 mm", "wrap=True"]),
    ("plane_text", {"text": "x " * 8000, "wrap": True}, ["5 mm", "write less"]),
    ("plane_text", {"height": True}, ["height", "True", "number"]),
    ("sphere_text", {"radius": _INF}, ["radius", "inf", "100"]),
    ("sphere_text", {"radius": "1"}, ["radius", "'1'", "number"]),
    ("sphere_text", {"radius": 0.2}, ["radius", "0.2", "[0.85, 100]"]),
    ("plane_text", {"damping": _NAN}, ["damping", "nan", "[0, 1]"]),
    ("plane_text", {"damping": -1}, ["damping", "-1", "[0, 1]"]),
    ("plane_text", {"pen_speed": _INF}, ["pen_speed", "inf", "(0, 1] m/s"]),
    ("plane_text", {"pen_speed": "fast"}, ["pen_speed", "'fast'", "number"]),
    ("plane_text", {"sharp_corner": 10.0}, ["sharp_corner", "10.0", "rad"]),
    ("plane_text", {"smoothing": 100.0}, ["smoothing", "100.0", "(0, 0.5] s"]),
    ("plane_text", {"min_move": 0.5}, ["min_move", "'blended'"]),  # a minjerk-only parameter
    ("plane_text", {"time_limit": _NAN}, ["time_limit", "nan", "finite"]),
    ("plane_text", {"time_limit": "10"}, ["time_limit", "'10'", "number"]),
    ("plane_text", {"time_limit": 5.0}, ["time_limit", "too short", "None"]),
    ("plane_text", {"random": "seed"}, ["random", "'seed'", "RandomState"]),
    ("plane_text", {"random": -1}, ["random", "-1", "2**32"]),
    ("plane_text", {"random": 1.5}, ["random", "1.5", "int"]),
    ("plane_text", {"environment_kwargs": {"bogus": 1}}, ["bogus", "flat_observation"]),
    ("plane_text", {"environment_kwargs": {"time_limit": 3}}, ["time_limit", "task_kwargs"]),
    ("plane_text", {"environment_kwargs": [1]}, ["environment_kwargs", "[1]", "dict"]),
    ("plane_text", {"environment_kwargs": {"flat_observation": "yes"}},
     ["flat_observation", "'yes'", "True or False"]),
    ("plane_text", {"controller": "mine"}, ["controller", "'mine'", "'external'"]),
    ("plane_text", {"timing": None}, ["timing", "None", "'minjerk'"]),
    ("plane_text", {"pen": 1}, ["pen", "1", "'normal'"]),
    ("plane_text", {"text": 5}, ["text", "5", "string"]),
    ("plane_text", {"radius": 1.3}, ["radius", "surface is 'plane'"]),  # a sphere's, a bottle's
    ("plane_name", {"name": None}, ["name", "None", "string"]),
    ("plane_name", {"student_id": 2025531120}, ["student_id", "2025531120", "string"]),
]


@pytest.mark.parametrize("task_name,kwargs,words", _BAD_KWARGS,
                         ids=[f"{t}-{sorted(k)[0]}-{i}" for i, (t, k, _) in enumerate(_BAD_KWARGS)])
def test_a_bad_task_kwarg_is_a_value_error_that_says_what_is_accepted(task_name, kwargs, words):
  with pytest.raises(ValueError) as error:
    robowriter_dmc.load(task_name, task_kwargs=kwargs)
  for word in words:
    assert word in str(error.value), (word, str(error.value))


def test_task_kwargs_must_be_a_dict():
  with pytest.raises(ValueError, match="task_kwargs takes a dict"):
    robowriter_dmc.load("plane_text", task_kwargs=["text"])


def test_the_default_time_limit_is_what_the_plan_needs_and_time_to_settle():
  env = robowriter_dmc.load("plane_text", task_kwargs={"text": "Hi"})
  # dm_control's Environment keeps its time limit private, with no getter.
  assert dm_control_compat.time_limit_s(env) == pytest.approx(env.task.minimum_time_limit_s())
  assert env.task.minimum_time_limit_s() == pytest.approx(env.task.plan.duration_s + 2.0)
  longer = robowriter_dmc.load("plane_text", task_kwargs={"text": "Hi", "time_limit": 100})
  assert dm_control_compat.time_limit_s(longer) == 100.0


def test_flat_observation_is_one_vector_of_every_observation():
  env = robowriter_dmc.load("plane_text", task_kwargs={"text": "Hi"},
                            environment_kwargs={"flat_observation": True})
  nested = robowriter_dmc.load("plane_text", task_kwargs={"text": "Hi"})
  size = sum(int(np.prod(s.shape)) for s in nested.observation_spec().values())
  assert env.observation_spec()["observations"].shape == (size,)
  flat, full = env.reset(), nested.reset()
  for _ in range(5):
    flat, full = env.step(np.zeros(6)), nested.step(np.zeros(6))
  np.testing.assert_array_equal(
      flat.observation["observations"],
      np.concatenate([np.ravel(full.observation[k]) for k in sorted(full.observation)]))
  env.observation_spec()["observations"].validate(flat.observation["observations"])
