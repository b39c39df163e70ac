"""dm_control's private parts that `robowriter_dmc.dm_control_compat` uses are still there, as used.

Each test names the private attribute or function it checks and runs the
compat function that relies on it, so a dm_control upgrade that moves one
fails here, saying what moved, before it shows as a wrong trajectory. The
last test checks that no other module of the package names them.
"""

import ast
import importlib.metadata
import inspect
import logging
import pathlib
import types

from dm_control import composer
from dm_control import mujoco as dm_mujoco
from dm_control import suite as dm_suite
from dm_control.composer import environment as environment_lib
from dm_control.composer import observation
from dm_control.composer.observation import updater as updater_lib
from dm_control.mujoco import engine
from dm_control.rl import control
from dm_control.utils import containers
import mujoco
import numpy as np
import pytest

import robowriter_dmc
from robowriter_dmc import dm_control_compat
from robowriter_dmc import suite as robowriter_suite

_DM_CONTROL = f"dm_control {importlib.metadata.version('dm_control')}"
_PACKAGE = pathlib.Path(robowriter_dmc.__file__).parent
_COMPAT = _PACKAGE / "dm_control_compat.py"
# The private names of dm_control that only dm_control_compat may use.
_PRIVATE_NAMES = frozenset({
    "_time_limit", "_contexts", "_DOMAINS", "_get_tasks", "_get_tasks_by_domain",
    "_make_observation_updater", "_delayed_observation_padding",
    "_strip_singleton_obs_buffer_dim", "_enabled_structure", "_enabled_list",
    "_physics_steps_per_control_step", "_step_counter", "_strip_singleton_buffer_dim",
    "_warnings_cause_exception", "_INVALID_PHYSICS_STATE", "_substep", "_hooks",
    "_before_substep", "_after_substep", "_physics_proxy", "_reset_next_step",
    "_observation_updater", "_n_sub_steps", "_raise_exception_on_physics_error",
    "_before_step", "_after_step", "_episode_step_count", "_STEPS_LOGGING_INTERVAL"})
# Private names with a public twin that the package uses instead, compat included.
_PUBLIC_TWINS = {"_scene": (engine.Camera, "scene")}
_STEPS = 40


def _changed(what):
  return f"{_DM_CONTROL} changed {what}: update robowriter_dmc/dm_control_compat.py"


def _parameters(function):
  return list(inspect.signature(function).parameters)


@pytest.fixture(scope="module")
def env():
  return robowriter_dmc.load("plane_text", task_kwargs={"text": "Hi", "random": 0})


def test_time_limit_s_reads_the_environments_time_limit(env):
  assert "time_limit" in _parameters(composer.Environment.__init__), _changed(
      "composer.Environment's time_limit argument")
  limit = dm_control_compat.time_limit_s(env)
  assert limit == env.task.minimum_time_limit_s() < float("inf"), _changed(
      "where composer.Environment keeps its time limit (`_time_limit`)")
  short = robowriter_dmc.load("plane_text", task_kwargs={"text": "Hi"})  # its own: it steps
  dm_control_compat.cut_time_limit_s(short, 0.01)
  short.reset()
  for _ in range(5):
    timestep = short.step(np.zeros(short.action_spec().shape))
  assert timestep.last() and short.physics.time() == pytest.approx(0.01), _changed(
      "how composer.Environment ends an episode at its time limit (`_time_limit`)")


def _physics_fields(physics):
  data = physics.data
  return [np.copy(x) for x in (data.time, data.qpos, data.qvel, data.act, data.qacc,
                               data.xpos, data.sensordata, data.actuator_force)]


def test_unchecked_physics_step_steps_as_physics_step_does(env):
  assert hasattr(engine.Physics, "_step_with_up_to_date_position_velocity"), _changed(
      "Physics.step's legacy step (`_step_with_up_to_date_position_velocity`)")
  assert "self.legacy_step" in inspect.getsource(engine.Physics.step), _changed(
      "how Physics.step chooses its legacy step (`legacy_step`)")
  assert env.physics.legacy_step is True, _changed("composer's `physics.legacy_step`")
  ours, theirs = env.physics.copy(), env.physics.copy()
  ours.legacy_step = theirs.legacy_step = True
  ours.data.ctrl[:] = theirs.data.ctrl[:] = np.linspace(-0.3, 0.3, ours.model.nu)
  step = dm_control_compat.unchecked_physics_step(ours)
  assert step != ours.step  # the unchecked path, not Physics.step itself
  for _ in range(_STEPS):
    step()
    theirs.step()
  for a, b in zip(_physics_fields(ours), _physics_fields(theirs)):
    np.testing.assert_array_equal(a, b, err_msg=_changed("what Physics.step does in a step"))
  assert ours.data.time == pytest.approx(_STEPS * ours.model.opt.timestep)


def test_unchecked_physics_step_leaves_other_steps_to_physics_step(env):
  physics = env.physics.copy()
  physics.legacy_step = False
  assert dm_control_compat.unchecked_physics_step(physics) == physics.step
  physics.legacy_step = True
  physics.model.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
  assert dm_control_compat.unchecked_physics_step(physics) == physics.step


def test_checked_physics_step_steps_as_physics_step_does(env):
  ours, theirs = env.physics.copy(), env.physics.copy()
  ours.legacy_step = theirs.legacy_step = True
  ours.data.ctrl[:] = theirs.data.ctrl[:] = np.linspace(-0.3, 0.3, ours.model.nu)
  step = dm_control_compat.checked_physics_step(ours)
  assert step != ours.step
  for _ in range(_STEPS):
    step()
    theirs.step()
  for a, b in zip(_physics_fields(ours), _physics_fields(theirs)):
    np.testing.assert_array_equal(a, b, err_msg=_changed("what Physics.step does in a step"))
  physics = env.physics.copy()
  physics.legacy_step = False
  assert dm_control_compat.checked_physics_step(physics) == physics.step


def _diverging(physics):
  physics.data.qvel[:] = np.nan  # MuJoCo warns of a bad qacc or qvel and resets the state
  return physics


def test_checked_physics_step_raises_and_logs_as_physics_steps_check_does(env):
  assert "{warning_names}" in engine._INVALID_PHYSICS_STATE, _changed(
      "the check's message `engine._INVALID_PHYSICS_STATE`")
  ours, theirs = _diverging(env.physics.copy()), _diverging(env.physics.copy())
  ours.legacy_step = theirs.legacy_step = True
  with pytest.raises(control.PhysicsError) as raised:
    theirs.step()
  with pytest.raises(control.PhysicsError) as ours_raised:
    dm_control_compat.checked_physics_step(ours)()
  assert str(ours_raised.value) == str(raised.value)
  np.testing.assert_array_equal(ours.data.warning.number, theirs.data.warning.number)
  # Inside suppress_physics_errors the check logs instead (`_warnings_cause_exception`).
  quiet = _diverging(env.physics.copy())
  quiet.legacy_step = True
  step = dm_control_compat.checked_physics_step(quiet)
  with quiet.suppress_physics_errors():
    assert quiet._warnings_cause_exception is False, _changed(
        "what suppress_physics_errors sets (`_warnings_cause_exception`)")
    step()
  assert quiet._warnings_cause_exception is True


def test_the_warning_counters_are_read_from_one_contiguous_view(env):
  """MuJoCo's mjWarningStat is {int lastinfo; int number;}: the check copies all of them at once."""
  data = env.physics.copy().data.ptr
  warnings, numbers = dm_control_compat._warning_stats(data)
  assert warnings.flags.c_contiguous and numbers == slice(1, None, 2), (
      "mujoco changed mjWarningStat's layout: the check reads the strided counters instead")
  data.warning.number[:] = np.arange(len(data.warning.number))
  data.warning.lastinfo[:] = -1
  np.testing.assert_array_equal(warnings[numbers], data.warning.number)
  np.testing.assert_array_equal(warnings[0::2], data.warning.lastinfo)


def test_rendering_contexts_if_made_sees_contexts_without_making_them():
  physics = dm_mujoco.Physics.from_xml_string("<mujoco><worldbody/></mujoco>")
  try:
    assert dm_control_compat.rendering_contexts_if_made(physics) is None
    made = physics.contexts  # the public property makes them
    assert made is not None and made.gl is not None and made.mujoco is not None
    assert dm_control_compat.rendering_contexts_if_made(physics) is made, _changed(
        "where Physics keeps its rendering contexts (`_contexts`)")
  finally:
    physics.free()


def test_the_cameras_scene_is_public():
  cls, name = _PUBLIC_TWINS["_scene"]
  assert isinstance(inspect.getattr_static(cls, name), property), _changed("Camera.scene")


def test_register_suite_domain_adds_a_domain_to_the_suites_tables(monkeypatch):
  assert isinstance(dm_suite._DOMAINS, dict), _changed("the suite's domain table `_DOMAINS`")
  assert _parameters(dm_suite._get_tasks) == ["tag"], _changed("suite._get_tasks(tag)")
  assert _parameters(dm_suite._get_tasks_by_domain) == ["tasks"], _changed(
      "suite._get_tasks_by_domain(tasks)")
  # Importing robowriter_dmc registered its domain.
  assert dm_suite._DOMAINS[robowriter_suite.DOMAIN] is robowriter_suite
  ours = {(robowriter_suite.DOMAIN, name) for name in robowriter_suite.ALL_TASKS}
  assert ours <= set(dm_suite.ALL_TASKS) and ours <= set(dm_suite.NO_REWARD_VIZ)
  # A new domain, registered and then taken out again.
  monkeypatch.setattr(dm_suite, "_DOMAINS", dict(dm_suite._DOMAINS))
  for table in ("ALL_TASKS", "TASKS_BY_DOMAIN", "EXTRA", "NO_REWARD_VIZ", "REWARD_VIZ"):
    monkeypatch.setattr(dm_suite, table, getattr(dm_suite, table))
  domain = types.ModuleType("compat_test_domain")
  domain.SUITE = containers.TaggedTasks()
  built = types.SimpleNamespace(task=types.SimpleNamespace())

  @domain.SUITE.add("quiet")
  def quiet():
    return built

  @domain.SUITE.add()
  def loud():
    return built
  before = set(dm_suite.ALL_TASKS)
  dm_control_compat.register_suite_domain("compat_test", domain, "quiet")
  assert set(dm_suite.ALL_TASKS) == before | {("compat_test", "quiet"), ("compat_test", "loud")}
  assert sorted(dm_suite.TASKS_BY_DOMAIN["compat_test"]) == ["loud", "quiet"]
  assert {("compat_test", "quiet"), ("compat_test", "loud")} <= set(dm_suite.EXTRA)
  assert ("compat_test", "quiet") in dm_suite.NO_REWARD_VIZ
  assert ("compat_test", "loud") in dm_suite.REWARD_VIZ
  assert dm_suite.load("compat_test", "loud") is built, _changed(
      "how suite.load finds a domain (`_DOMAINS`)")


def test_the_updater_and_environment_keep_what_the_quick_updater_reads(env):
  assert _parameters(observation.Updater.__init__)[1:5] == [
      "observables", "physics_steps_per_control_step", "strip_singleton_buffer_dim",
      "pad_with_initial_value"], _changed("observation.Updater's arguments")
  assert callable(getattr(composer.Environment, "_make_observation_updater", None)), _changed(
      "composer.Environment's updater factory `_make_observation_updater`")
  for name in ("_delayed_observation_padding", "_strip_singleton_obs_buffer_dim"):
    assert hasattr(env, name), _changed(f"composer.Environment's `{name}`")
  updater = env._observation_updater
  assert isinstance(updater, dm_control_compat._QuickUpdater), _changed(
      "when composer.Environment calls `_make_observation_updater`")
  for name in ("_enabled_structure", "_enabled_list", "_physics_steps_per_control_step",
               "_step_counter", "_strip_singleton_buffer_dim"):
    assert hasattr(updater, name), _changed(f"observation.Updater's `{name}`")
  assert updater._enabled_list, "no enabled observables to check"
  for enabled in updater._enabled_list:
    for name in ("update_interval", "delay", "buffer_size", "update_schedule", "buffer",
                 "observation_callable"):
      assert hasattr(enabled, name), _changed(f"the updater's enabled observables' `{name}`")
    assert callable(enabled.buffer.read), _changed("the observables' buffers' `read`")
  assert (updater_lib.DEFAULT_UPDATE_INTERVAL, updater_lib.DEFAULT_DELAY) == (1, 0), _changed(
      "the updater's plain observable (DEFAULT_UPDATE_INTERVAL, DEFAULT_DELAY)")


def _calls_in_order(source, calls):
  """Whether `source` has each of `calls`, each after the one before."""
  at = 0
  for call in calls:
    at = source.find(call, at)
    if at < 0:
      return False
  return True


def test_composers_step_is_the_one_the_direct_step_takes(env):
  """The direct step makes composer's calls in composer's order: if composer changes its step,
  this names what moved."""
  step = inspect.getsource(composer.Environment.step)
  assert _calls_in_order(step, [
      "self._reset_next_step", "self._hooks.before_step(",
      "self._observation_updater.prepare_for_next_control_step()", "self._substep(",
      "except control.PhysicsError", "self._raise_exception_on_physics_error",
      "self._hooks.after_step(", "self._observation_updater.update()",
      "self._task.get_reward(", "self._task.get_discount(",
      "self._task.should_terminate_episode(", "self._time_limit",
      "self._observation_updater.get_observation()", "StepType.MID", "StepType.LAST"]), _changed(
          "composer.Environment.step, which QuickObservationEnvironment.step takes directly")
  substep = inspect.getsource(composer.Environment._substep)
  assert _calls_in_order(substep, [
      "self._hooks.before_substep(", "self._physics.step()", "self._hooks.after_substep("]), (
          _changed("composer.Environment._substep"))
  for name in ("_reset_next_step", "_hooks", "_observation_updater", "_n_sub_steps",
               "_physics_proxy", "_raise_exception_on_physics_error", "_time_limit"):
    assert hasattr(env, name), _changed(f"composer.Environment's `{name}`")
  hooks = inspect.getsource(environment_lib._EnvironmentHooks.before_step)
  assert _calls_in_order(hooks, [
      "self._episode_step_count += 1", "_STEPS_LOGGING_INTERVAL", "logging.info(",
      "self._task.before_step(", "self._before_step.entity_hooks", "self._before_step.extra_hooks"
  ]), _changed("composer's hooks' `before_step`, which the direct step takes for the task's own")
  assert _calls_in_order(inspect.getsource(environment_lib._EnvironmentHooks.after_step), [
      "self._task.after_step(", "self._after_step.entity_hooks", "self._after_step.extra_hooks"
  ]), _changed("composer's hooks' `after_step`")
  assert isinstance(environment_lib._STEPS_LOGGING_INTERVAL, int)
  assert hasattr(env._hooks, "_episode_step_count"), _changed("composer's hooks' step count")
  for name in ("_before_substep", "_after_substep", "_before_step", "_after_step"):
    hook = getattr(env._hooks, name, None)
    assert hasattr(hook, "entity_hooks") and hasattr(hook, "extra_hooks"), _changed(
        f"composer's hooks' `{name}`")
  env.reset()
  assert env._direct_step is not None, "the writing tasks' environments step directly"
  assert env._observation_updater._read is not None, "and read their observations at once"


def _general_path_calls(monkeypatch):
  calls = []
  upstream = observation.Updater.prepare_for_next_control_step

  def counted(self):
    calls.append(self)
    return upstream(self)
  monkeypatch.setattr(observation.Updater, "prepare_for_next_control_step", counted)
  return calls


def _composers_own(quick, task_name, kwargs, **environment_kwargs):
  """composer.Environment itself, on the same task as `quick`, set up as the suite sets ours."""
  return composer.Environment(
      robowriter_dmc.load(task_name, task_kwargs=kwargs).task,
      time_limit=dm_control_compat.time_limit_s(quick), random_state=kwargs.get("random"),
      **dict(dict(strip_singleton_obs_buffer_dim=True, raise_exception_on_physics_error=False,
                  recompile_mjcf_every_episode=False), **environment_kwargs))


def _assert_same_timesteps(a, b, where):
  assert (a.step_type, a.reward, a.discount) == (b.step_type, b.reward, b.discount), where
  assert list(a.observation) == list(b.observation), where
  for key, value in a.observation.items():
    other = b.observation[key]
    assert (value.dtype, value.shape) == (other.dtype, other.shape), f"{key} {where}"
    assert value.tobytes() == other.tobytes(), f"{key} {where}: {_changed('the updater')}"


def _step_both(quick, plain, steps, actions=None):
  """Steps both `steps` times (zeros, or `actions(step)`), past the episodes' ends; checks that
  they give the same timesteps throughout. Returns the number of episodes begun."""
  a, b = quick.reset(), plain.reset()
  episodes = 1
  for step in range(steps):
    _assert_same_timesteps(a, b, f"at step {step}")
    action = np.zeros(6) if actions is None else actions(step)
    episodes += a.last()
    a, b = quick.step(action), plain.step(action)
  return episodes


def test_the_quick_environment_observes_and_steps_what_composers_own_does(monkeypatch):
  kwargs = {"text": "Hi", "random": 0}
  quick = robowriter_dmc.load("plane_text", task_kwargs=kwargs)
  plain = _composers_own(quick, "plane_text", kwargs)
  assert type(plain._observation_updater) is observation.Updater
  calls = _general_path_calls(monkeypatch)
  steps = int(round(quick.task.minimum_time_limit_s() / quick.control_timestep())) + 50
  assert _step_both(quick, plain, steps) == 2  # into a second episode, after a reset
  # Composer's own took its general path every step; ours never needed it.
  assert [c for c in calls if c is plain._observation_updater] and not [
      c for c in calls if c is quick._observation_updater]
  assert quick._direct_step is not None and quick._observation_updater._read is not None
  # It counts the episode's steps as composer's hooks do (they log every so many).
  assert quick._hooks._episode_step_count == plain._hooks._episode_step_count > 0


@pytest.mark.parametrize("task_name,kwargs", [
    ("sphere_text", {"text": "Hi", "random": 1, "contact": True}),  # pen_force
    ("plane_text", {"text": "Hi", "random": 2, "surface_jitter": True}),  # surface_offset
    ("sphere_text", {"text": "Hi", "random": 3, "controller": "external"}),
])
def test_every_observation_of_every_mode_is_composers_own(task_name, kwargs):
  quick = robowriter_dmc.load(task_name, task_kwargs=kwargs)
  plain = _composers_own(quick, task_name, kwargs)
  rng = np.random.RandomState(5)
  spec = quick.action_spec()
  offsets = rng.uniform(spec.minimum, spec.maximum, (400, 6)) * 0.05
  _step_both(quick, plain, 400, lambda step: offsets[step])
  assert quick._observation_updater._read is not None


def _corrupted(value, random_state):
  return value + random_state.normal(size=value.shape)


@pytest.mark.parametrize("change,direct,together", [
    ("corruptor", True, False),  # each read on its own, corrupted as composer corrupts it
    ("buffer_size", False, False),  # composer's own buffers
    ("strip", False, False),  # composer's own buffers, with their leading dimension
    ("disabled", True, False),  # not all of them: each read on its own
])
def test_observables_set_up_otherwise_are_observed_as_composer_observes_them(
    change, direct, together):
  kwargs = {"text": "Hi", "random": 0}
  environment_kwargs = {"strip_singleton_obs_buffer_dim": False} if change == "strip" else {}
  quick = robowriter_dmc.load("plane_text", task_kwargs=kwargs,
                              environment_kwargs=environment_kwargs)
  plain = _composers_own(quick, "plane_text", kwargs, **environment_kwargs)
  for env in (quick, plain):
    observables = env.task.observables
    if change == "corruptor":
      observables["joint_pos"].corruptor = _corrupted
    elif change == "buffer_size":
      observables["pen_tip_pos"].buffer_size = 2
    elif change == "disabled":
      observables["progress"].enabled = False
  _step_both(quick, plain, 300)
  updater = quick._observation_updater
  assert updater.direct is direct and (updater.direct and updater._read is not None) is together


def test_the_direct_step_logs_a_long_episode_as_composers_hooks_do(caplog):
  kwargs = {"text": "Hi", "random": 0}
  quick = robowriter_dmc.load("plane_text", task_kwargs=kwargs)
  plain = _composers_own(quick, "plane_text", kwargs)
  logged = []
  for stepped in (quick, plain):
    stepped.reset()
    stepped._hooks._episode_step_count = environment_lib._STEPS_LOGGING_INTERVAL - 1
    caplog.clear()
    with caplog.at_level(logging.INFO):
      stepped.step(np.zeros(6))
    logged.append([r.getMessage() for r in caplog.records if "running for" in r.getMessage()])
  assert quick._direct_step is not None and quick._direct_step[-1]  # the direct step's own count
  assert logged[0] == logged[1] == [
      f"The current episode has been running for {environment_lib._STEPS_LOGGING_INTERVAL} steps."]


@pytest.mark.parametrize("hook_name,direct", [
    ("after_substep", False),  # composer's own step
    ("before_step", True), ("after_step", True),  # the direct step, through composer's hooks
])
def test_with_an_extra_hook_the_environment_steps_as_composers_own(hook_name, direct):
  kwargs = {"text": "Hi", "random": 0}
  quick = robowriter_dmc.load("plane_text", task_kwargs=kwargs)
  plain = _composers_own(quick, "plane_text", kwargs)
  seen = []
  for env in (quick, plain):
    env.add_extra_hook(hook_name, lambda *args: seen.append(len(args)))
  _step_both(quick, plain, 100)
  assert seen == [3 if hook_name == "before_step" else 2] * (2 * 100)
  for _ in range(2):  # before and after a reset
    assert (quick._direct_step is not None) is direct
    assert not direct or not quick._direct_step[-1]  # not the task's hooks alone
    quick.reset()


def _names_in(tree):
  """(line, name) of every attribute, definition, import and string constant in `tree`."""
  for node in ast.walk(tree):
    if isinstance(node, ast.Attribute):
      yield node.lineno, node.attr
    elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
      yield node.lineno, node.name
    elif isinstance(node, ast.alias):
      yield node.lineno, node.name.rsplit(".", 1)[-1]
    elif isinstance(node, ast.Constant) and isinstance(node.value, str):
      yield node.lineno, node.value  # getattr(env, "_time_limit")


def test_only_the_compat_module_names_dm_controls_private_parts():
  found = []
  for path in sorted(_PACKAGE.rglob("*.py")):
    tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
    banned = set(_PUBLIC_TWINS) | (set() if path == _COMPAT else _PRIVATE_NAMES)
    found += [f"{path.relative_to(_PACKAGE.parent)}:{line}: {name}"
              for line, name in _names_in(tree) if name in banned]
  assert not found, ("dm_control's private names outside robowriter_dmc/dm_control_compat.py "
                     "(add a function there and call it):\n" + "\n".join(found))
  # And the list above is what the compat module does use.
  used = {name for _, name in _names_in(ast.parse(_COMPAT.read_text(encoding="utf-8")))}
  assert _PRIVATE_NAMES <= used, f"dm_control_compat no longer uses {sorted(_PRIVATE_NAMES - used)}"
