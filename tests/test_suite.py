"""Loading the tasks: the registry, dm_control.suite, specs and bad input."""

from dm_control import suite as dm_suite
import numpy as np
import pytest

import robowriter_dmc
from robowriter_dmc import suite

_TASKS = ("plane_name", "plane_text", "sphere_name", "sphere_text")


def test_the_four_tasks_are_registered():
  assert set(robowriter_dmc.ALL_TASKS) == set(_TASKS)
  assert set(dm_suite.TASKS_BY_DOMAIN["robowriter"]) == set(_TASKS)
  assert {("robowriter", t) for t in _TASKS} <= set(dm_suite.ALL_TASKS)
  assert set(suite.SUITE.tagged("sphere")) == {"sphere_name", "sphere_text"}


def test_dm_control_suite_loads_a_task_with_kwargs():
  env = dm_suite.load("robowriter", "sphere_text", task_kwargs={"text": "Hi", "convex": True})
  assert env.task.text == "Hi" and env.task.surface.convex


@pytest.mark.parametrize("task_name", _TASKS)
def test_specs_match_observations(task_name):
  env = robowriter_dmc.load(task_name, task_kwargs={"text": "Hi"} if "text" in task_name else {})
  timestep = env.reset()
  spec = env.observation_spec()
  assert set(spec) == {"joint_pos", "joint_vel", "pen_tip_pos", "pen_target_pos", "pen_down",
                       "progress"}
  for _ in range(3):
    for name, value in timestep.observation.items():
      spec[name].validate(value)
    timestep = env.step(env.action_spec().generate_value())
  action_spec = env.action_spec()
  assert action_spec.shape == (6,)
  np.testing.assert_array_equal(action_spec.generate_value(), np.zeros(6))  # follows the plan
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
