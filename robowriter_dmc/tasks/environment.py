"""The writing tasks' `composer.Environment`: the suite's `flat_observation`, and a quicker step.

Two differences from `composer.Environment`, neither of which changes what a
step computes:

- `flat_observation=True` gives one flat float64 vector under
  `control.FLAT_OBSERVATION_KEY` (the observations in their names'
  alphabetical order), as `dm_control.suite` environments do, so
  `environment_kwargs=dict(flat_observation=True)` works the suite's way.
- Composer's observation updater plans each observable's updates ahead and
  drops the ones nobody reads. With one physics step per control step (ours:
  both 2 ms) it takes that general path for every plain observable, which
  costs more than the physics and the controller together. `_Updater` takes
  the short path composer already has for plain observables whenever it
  gives the same schedule, which here is always.
"""

import collections

from dm_control import composer
from dm_control.composer import observation
from dm_control.composer.observation import updater as updater_lib
from dm_control.rl import control
from dm_env import specs
import numpy as np


class _Updater(observation.Updater):
  """composer's `Updater`, with its short path for plain observables taken more often.

  A plain observable (update interval 1, no delay) whose buffer holds no more
  than one control step's physics steps is updated on exactly the last
  `buffer_size` physics steps of each control step. Upstream takes that path
  only when the buffer is strictly shorter than a control step; for a buffer
  as long as the step, its general path schedules the same updates and then
  drops the unobserved ones, each step. The other observables take the
  general path, as upstream.
  """

  def prepare_for_next_control_step(self):
    if self._enabled_structure is None:
      raise RuntimeError("`reset` must be called before `before_step`.")
    steps = self._physics_steps_per_control_step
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


class WritingEnvironment(composer.Environment):
  """A `composer.Environment` that can also flatten its observations.

  Args:
    task: the `WritingTask`.
    flat_observation: if True, observations are one flat float64 array
      under the key "observations" (`control.FLAT_OBSERVATION_KEY`).
    **kwargs: `composer.Environment`'s own keyword arguments.
  """

  def __init__(self, task, flat_observation=False, **kwargs):
    self._flat_observation = bool(flat_observation)
    super().__init__(task, **kwargs)

  def _make_observation_updater(self):
    pad_with_initial_value = (
        self._delayed_observation_padding == composer.ObservationPadding.INITIAL_VALUE)
    return _Updater(self._task.observables, self._task.physics_steps_per_control_step,
                    self._strip_singleton_obs_buffer_dim, pad_with_initial_value)

  def reset(self):
    return self._flatten(super().reset())

  def step(self, action):
    return self._flatten(super().step(action))

  def observation_spec(self):
    spec = super().observation_spec()
    if not self._flat_observation:
      return spec
    size = sum(int(np.prod(s.shape)) for s in spec.values())
    return collections.OrderedDict(
        [(control.FLAT_OBSERVATION_KEY,
          specs.Array((size,), np.float64, name=control.FLAT_OBSERVATION_KEY))])

  def _flatten(self, timestep):
    if not self._flat_observation:
      return timestep
    return timestep._replace(observation=control.flatten_observation(timestep.observation))
