"""The private parts of dm_control that robowriter_dmc relies on, each behind one small function.

dm_control (1.0.52, environment.txt's pin) has no public way to do what these
do. Each says what it reaches into and why. `tests/test_dm_control_compat.py`
checks that every name used here still exists in the shape used here, runs
each function once, and checks that no other module of the package names
them: a dm_control upgrade that moves one fails there, naming what moved,
instead of as a wrong trajectory or a slow step.

Not here: composer's subclass hooks (`Entity._build`,
`Entity._build_observables`, and `Observables`'s `self._entity`), which are
the documented way to write a composer entity.

This module imports nothing of robowriter_dmc: every floor from the entities up
may use it.
"""

from absl import logging
from dm_control import composer
from dm_control.composer import environment as environment_lib
from dm_control.composer import observation
from dm_control.composer.observation import updater as updater_lib
from dm_control.mujoco import engine
from dm_control.rl import control
import dm_env
import mujoco
import numpy as np


def time_limit_s(env):
  """The simulated time at which `env` ends an episode, s (inf: no limit).

  Reaches into `composer.Environment._time_limit`: the environment keeps its
  `time_limit` argument there and has no getter. The fast runner ends an
  episode where `Environment.step` would.

  Args:
    env: a `composer.Environment`.
  """
  return getattr(env, "_time_limit", float("inf"))


def cut_time_limit_s(env, time_limit_s):
  """Ends `env`'s episodes at `time_limit_s`, s, shorter than the suite allows.

  The suite refuses a `time_limit` shorter than the plan (a mistake, most
  times); a test or a demonstration of an episode cut short sets
  `composer.Environment._time_limit` here instead, where the environment
  reads it each step.
  """
  env._time_limit = float(time_limit_s)


def unchecked_physics_step(physics):
  """A function taking one physics step as `physics.step()` does, without its per-step checks.

  With `legacy_step` (which composer sets on its physics) and an integrator
  other than RK4, `Physics.step` runs the private
  `Physics._step_with_up_to_date_position_velocity`: mj_step2 finishes the
  step, then mj_step1 brings the position and velocity quantities up to
  date. This does the same for one step without `check_invalid_state`
  around it, which on the writing tasks takes longer than the step itself
  (`physics.step()` about 2.5 times as long as this); other integrators and
  settings get `physics.step` itself. No public API steps without the check.

  Args:
    physics: a `dm_control.mujoco.Physics`.

  Returns:
    A function of no arguments.
  """
  model, data = physics.model.ptr, physics.data.ptr
  if not getattr(physics, "legacy_step", False) or (
      model.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4):
    return physics.step

  def unchecked_step():
    mujoco.mj_step2(model, data)
    mujoco.mj_step1(model, data)
  return unchecked_step


def rendering_contexts_if_made(physics):
  """`physics`'s rendering contexts if it has made them, else None.

  Reaches into `Physics._contexts`: the public `physics.contexts` makes the
  contexts (a GL context) when there are none, which a physics that never
  renders should not pay for, and nothing public says whether they exist.

  Args:
    physics: a `dm_control.mujoco.Physics`.

  Returns:
    The `Contexts` (with `.gl` and `.mujoco`), or None.
  """
  return physics._contexts or None


def register_suite_domain(name, module, no_reward_viz_tag):
  """Adds a domain to `dm_control.suite`, so `suite.load(name, ...)` and its task lists see it.

  dm_control has no public hook for new domains: its suite finds domains
  among its own modules (those with a `SUITE`) at import time, keeps them in
  the private `_DOMAINS`, and derives `ALL_TASKS`, `TASKS_BY_DOMAIN`,
  `EXTRA`, `NO_REWARD_VIZ` and `REWARD_VIZ` from it with its private
  `_get_tasks(tag)` and `_get_tasks_by_domain(tasks)`. This adds `module` to
  `_DOMAINS` and rebuilds the lists the same way.

  Args:
    name: the domain's name.
    module: the module holding its `SUITE` (a `containers.TaggedTasks`).
    no_reward_viz_tag: the suite's tag for tasks that do not colour the
      scene by reward ("no_reward_visualization").
  """
  # Here, not at the top: importing dm_control.suite imports every one of its domains.
  from dm_control import suite as dm_suite
  dm_suite._DOMAINS[name] = module
  dm_suite.ALL_TASKS = dm_suite._get_tasks(tag=None)
  dm_suite.TASKS_BY_DOMAIN = dm_suite._get_tasks_by_domain(dm_suite.ALL_TASKS)
  dm_suite.EXTRA = tuple(sorted(set(dm_suite.ALL_TASKS) - set(dm_suite.BENCHMARKING)))
  dm_suite.NO_REWARD_VIZ = dm_suite._get_tasks(tag=no_reward_viz_tag)
  dm_suite.REWARD_VIZ = tuple(sorted(set(dm_suite.ALL_TASKS) - set(dm_suite.NO_REWARD_VIZ)))


def checked_physics_step(physics):
  """A function taking one physics step exactly as `physics.step()` does, its check included.

  `Physics.step` wraps the step in `check_invalid_state`, a context manager
  that copies MuJoCo's warning counters before the step and compares them
  after, element by element, in numpy: on the writing tasks that costs more
  than the step itself. This takes the step as `unchecked_physics_step`
  does and compares MuJoCo's warning statistics as bytes (`_warning_stats`);
  only when they changed (MuJoCo warned) does it make the check's own
  comparison of the counters, and then it raises
  `control.PhysicsError` with the check's message, or logs it inside
  `physics.suppress_physics_errors()`, as the check does.

  Reaches into `Physics._warnings_cause_exception` (what
  `suppress_physics_errors` sets) and the module's message
  `engine._INVALID_PHYSICS_STATE`. Other integrators and settings get
  `physics.step` itself.

  Args:
    physics: a `dm_control.mujoco.Physics` (or composer's weak proxy of one).

  Returns:
    A function of no arguments.
  """
  unchecked = unchecked_physics_step(physics)
  if unchecked == physics.step:
    return physics.step
  counters = physics.data.ptr.warning.number  # a view: MuJoCo counts into it
  warnings, numbers = _warning_stats(physics.data.ptr)
  names = list(mujoco.mjtWarning.__members__)

  def checked_step():
    before = warnings.tobytes()
    unchecked()
    if warnings.tobytes() != before:
      new = np.greater(counters, np.frombuffer(before, counters.dtype)[numbers])
      if any(new):
        message = engine._INVALID_PHYSICS_STATE.format(
            warning_names=", ".join(np.compress(new, names)))
        if physics._warnings_cause_exception:
          raise control.PhysicsError(message)
        logging.warning(message)  # the check's `logging.warn`, by its own name
  return checked_step


def _warning_stats(data):
  """MuJoCo's warning statistics, one contiguous view, and the counters' place in it.

  `mjWarningStat` is {int lastinfo; int number;}: all of them are copied in
  one go, where the strided `number` view takes three times as long. Laid
  out otherwise: the counters themselves.
  """
  lastinfo, number = data.warning.lastinfo, data.warning.number
  if (lastinfo.dtype == number.dtype == np.int32 and lastinfo.strides == number.strides == (8,)
      and number.ctypes.data - lastinfo.ctypes.data == 4):
    return (np.lib.stride_tricks.as_strided(lastinfo, (2 * len(number),), (4,), writeable=False),
            slice(1, None, 2))
  return number, slice(None)


def _is_plain(enabled):
  """Whether composer's updater would update an enabled observable on every physics step,
  deliver it at once and keep only the last value: the case `_QuickUpdater` reads directly."""
  return (enabled.update_interval == updater_lib.DEFAULT_UPDATE_INTERVAL
          and enabled.delay == updater_lib.DEFAULT_DELAY
          and enabled.buffer_size == 1 and enabled.observable.aggregator is None)


class _QuickUpdater(observation.Updater):
  """composer's `Updater`, reading plain observables directly, and its short path taken more often.

  An observable updated every physics step, not delayed, whose buffer
  holds one value and has no leading buffer dimension (the suite's
  `strip_singleton_obs_buffer_dim=True`), without an aggregator, is
  observed at the last physics step of each control step, and read as
  that value. When every enabled observable is such (the writing tasks'
  are), this updater calls each one's observation callable exactly then,
  as composer's would, and gives those values: no update schedules, no
  buffers, and no copies where the observable promises a new array each
  call (`returns_new_array`, without a corruptor). composer's updater
  stores a copy of each value and reads a copy of that. When, further, the
  enabled observables are exactly those of one `observations` object (its
  `names`, in order), their values come from one call of its `read()`,
  which gives them all (the writing task's shared per-step read). The
  observations are the same arrays, in the same order; each callable (and
  corruptor) is called as often as composer's calls it, and when, unless
  `read()` stands for them all. With one physics step per control step,
  `observe_one_step` makes the control step's three calls in one.

  Otherwise a plain observable whose buffer holds no more than one control
  step's physics steps is still scheduled on exactly the last `buffer_size`
  physics steps of each control step: upstream takes that path only when
  the buffer is strictly shorter than a control step; for a buffer as long
  as the step, its general path schedules the same updates and then drops
  the unobserved ones, each step. The other observables take the general
  path, as upstream.

  Reaches into the updater's private state (`_enabled_structure`,
  `_enabled_list`, `_physics_steps_per_control_step`, `_step_counter`,
  `_strip_singleton_buffer_dim`) and its enabled observables'
  `update_schedule` and `buffer`: the updater has no public hook for its
  schedule.
  """

  direct = False  # until `reset`: whether it reads its observables directly

  def reset(self, physics, random_state):
    super().reset(physics, random_state)
    enabled = self._enabled_structure
    self.direct = (type(enabled) is dict and self._strip_singleton_buffer_dim
                   and all(_is_plain(e) for e in enabled.values()))
    self._due = None
    if not self.direct:
      return
    self._calls = [(name, e.observation_callable,
                    bool(getattr(e.observable, "returns_new_array", False))
                    and not e.observable.corruptor) for name, e in enabled.items()]
    together = {id(getattr(e.observable, "observations", None)) for e in enabled.values()}
    first = next(iter(enabled.values()), None)
    observations = getattr(getattr(first, "observable", None), "observations", None)
    self._read = None
    if (len(together) == 1 and observations is not None
        and tuple(enabled) == tuple(observations.names) and all(own for _, _, own in self._calls)):
      self._read = observations.read
    self._reader = self._read or self._read_each
    # The reset's values, which composer's updater has just buffered: read as it reads them.
    self._values = {name: e.buffer.read(self._step_counter) for name, e in enabled.items()}
    self._own = True  # whether `_values` may be handed out as they are

  def prepare_for_next_control_step(self):
    if self._enabled_structure is None:
      raise RuntimeError("`reset` must be called before `before_step`.")
    steps = self._physics_steps_per_control_step
    if self.direct:
      self._due = self._step_counter + steps  # the control step's last physics step
      return
    general = []
    for enabled in self._enabled_list:
      if (enabled.update_interval == updater_lib.DEFAULT_UPDATE_INTERVAL
          and enabled.delay == updater_lib.DEFAULT_DELAY
          and enabled.buffer_size <= steps and not enabled.update_schedule):
        for i in reversed(range(enabled.buffer_size)):
          enabled.update_schedule.append((self._step_counter + steps - i,
                                          updater_lib.DEFAULT_DELAY))
      else:
        general.append(enabled)
    if general:
      enabled_list = self._enabled_list
      try:
        self._enabled_list = general
        super().prepare_for_next_control_step()
      finally:
        self._enabled_list = enabled_list

  def update(self):
    if not self.direct:
      return super().update()
    self._step_counter += 1
    if self._step_counter == self._due:
      self._values = self._reader()
      self._own = True

  def _read_each(self):  # a new array as it is, else a copy now, as composer's buffer takes one
    return {name: call() if new else np.array(call()) for name, call, new in self._calls}

  def observe_one_step(self):
    """A direct updater's control step of one physics step: its three calls' values, in one.

    `prepare_for_next_control_step`, `update` and `get_observation`, called
    where `update` is: the observations read then, handed out.
    """
    self._step_counter += 1
    self._due = self._step_counter
    values = self._values = self._reader()
    self._own = False
    return values

  def get_observation(self):
    if not self.direct:
      return super().get_observation()
    if self._own:  # each step's values handed out once as they are; copies if read again
      self._own = False
      return self._values
    return {name: value.copy() for name, value in self._values.items()}


class QuickObservationEnvironment(composer.Environment):
  """A `composer.Environment` that steps and observes the same, for less.

  - Its observation updater is `_QuickUpdater`: composer's plans each
    observable's updates ahead and drops the ones nobody reads, and buffers
    and copies each value twice, which with one physics step per control
    step costs more than the physics and the controller together
    (bench/env_step.py).
  - Each physics step is `checked_physics_step`: `physics.step()`, with its
    check made cheaply.
  - `step` is composer's `Environment.step`, the same calls in the same
    order, written for one physics step per control step whose substep
    hooks are composer.Task's empty ones: composer's, for the general case,
    goes through a loop of substeps and their hooks, and the physics'
    wrapper for its time. The step's own hooks are composer's hooks', or,
    when the task's are the only ones (no entity's, no extra hook), the
    task's called directly, the step counted and logged as the hooks count
    and log it. The timestep is made as `TimeStep(...)` makes its tuple.
    Otherwise it is composer's own.

  What a step computes, and what it observes, is unchanged.

  Overrides the private factory `Environment._make_observation_updater`,
  built as upstream builds it from the private `_delayed_observation_padding`
  and `_strip_singleton_obs_buffer_dim` (composer takes no updater from
  outside: it is a class, not a function, because composer calls the
  factory on itself), and the private `Environment._substep`. Its `step`
  reads composer's private state: `_reset_next_step`, `_hooks` (its
  `_before_step`, `_after_step`, `_before_substep` and `_after_substep`
  hooks' `entity_hooks` and `extra_hooks`, and its `_episode_step_count`,
  logged every `environment._STEPS_LOGGING_INTERVAL` steps),
  `_observation_updater`, `_n_sub_steps`, `_physics_proxy`, `_time_limit`,
  `_raise_exception_on_physics_error`.
  """

  _stepped_physics = None

  def _make_observation_updater(self):
    pad_with_initial_value = (
        self._delayed_observation_padding == composer.ObservationPadding.INITIAL_VALUE)
    return _QuickUpdater(self.task.observables, self.task.physics_steps_per_control_step,
                         self._strip_singleton_obs_buffer_dim, pad_with_initial_value)

  def _physics_step_now(self):
    """`checked_physics_step` of the physics now (a new one after a recompile)."""
    physics = self._physics_proxy
    if physics is not self._stepped_physics:
      self._physics_step = checked_physics_step(physics)
      self._stepped_data = physics.data.ptr
      self._stepped_physics = physics
    return self._physics_step

  def _substep(self, action):
    physics, random_state = self._physics_proxy, self.random_state
    self._hooks.before_substep(physics, action, random_state)
    self._physics_step_now()()
    self._hooks.after_substep(physics, random_state)

  def reset(self):
    timestep = super().reset()
    self._direct_step = self._direct_step_state()
    return timestep

  def add_extra_hook(self, hook_name, hook_callable):
    super().add_extra_hook(hook_name, hook_callable)
    self._direct_step = self._direct_step_state()

  _direct_step = None  # until `reset`

  def _direct_step_state(self):
    """What `step`'s direct path uses, or None where it may not take it: with more than one
    substep, an updater that is not direct, or substep hooks other than the task's own
    composer.Task ones (which do nothing)."""
    hooks = self._hooks
    task = self.task
    if not (self._n_sub_steps == 1 and self._observation_updater.direct
            and type(task).before_substep is composer.Task.before_substep
            and type(task).after_substep is composer.Task.after_substep
            and not any(getattr(hooks, name).entity_hooks or getattr(hooks, name).extra_hooks
                        for name in ("_before_substep", "_after_substep"))):
      return None
    # The task's own step hooks alone (no entity's, no extra ones): called here, not through
    # `hooks`, which counts the step, calls them and loops over none.
    task_hooks_only = not any(getattr(hooks, name).entity_hooks or getattr(hooks, name).extra_hooks
                              for name in ("_before_step", "_after_step"))
    return (hooks, self._physics_proxy, self.random_state, task, self._observation_updater,
            self._physics_step_now(), self._stepped_data, task_hooks_only)

  def step(self, action):
    direct = self._direct_step
    if direct is None or self._reset_next_step:
      return super().step(action)
    hooks, physics, random_state, task, updater, step, data, task_hooks_only = direct
    if task_hooks_only:  # `hooks.before_step`'s count and log, then the task's hook
      count = hooks._episode_step_count = hooks._episode_step_count + 1
      if count % _LOG_EVERY_STEPS == 0:
        logging.info("The current episode has been running for %d steps.", count)
      task.before_step(physics, action, random_state)
    else:
      hooks.before_step(physics, action, random_state)
    try:
      step()
      physics_is_divergent = False
    except control.PhysicsError as e:
      if self._raise_exception_on_physics_error:
        raise
      logging.warning(e)
      physics_is_divergent = True
    if task_hooks_only:
      task.after_step(physics, random_state)
    else:
      hooks.after_step(physics, random_state)
    observation_ = updater.observe_one_step()  # prepared, updated and handed out
    if not physics_is_divergent:
      reward = task.get_reward(physics)
      discount = task.get_discount(physics)
      terminating = task.should_terminate_episode(physics) or data.time >= self._time_limit
    else:
      reward, discount, terminating = 0.0, 0.0, True
    if not terminating:  # `TimeStep(...)`'s tuple, made without its generated `__new__`
      return _new_tuple(_TimeStep, (_MID, reward, discount, observation_))
    self._reset_next_step = True
    return _new_tuple(_TimeStep, (_LAST, reward, discount, observation_))


_TimeStep, _MID, _LAST = dm_env.TimeStep, dm_env.StepType.MID, dm_env.StepType.LAST
_new_tuple = tuple.__new__
_LOG_EVERY_STEPS = environment_lib._STEPS_LOGGING_INTERVAL
