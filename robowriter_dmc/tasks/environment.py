"""The writing tasks' `composer.Environment`: the suite's `flat_observation`, and a quicker step.

Two differences from `composer.Environment`, neither of which changes what a
step computes or observes:

- `flat_observation=True` gives one flat float64 vector under
  `control.FLAT_OBSERVATION_KEY` (the observations in their names'
  alphabetical order), as `dm_control.suite` environments do, so
  `environment_kwargs=dict(flat_observation=True)` works the suite's way
  (a `FlatWritingEnvironment`, which flattens each timestep).
- Composer's step, with one physics step per control step (ours: both
  2 ms), spent more on its observation bookkeeping than on the controller:
  each plain observable's updates scheduled, buffered and copied twice,
  the physics' check around each step made with numpy, a loop of substeps
  and their empty hooks. The base class,
  `dm_control_compat.QuickObservationEnvironment`, makes the same calls in
  the same order without them: its updater reads the task's observations
  at once (`writing._Observations.read`), when composer's would read each,
  and the check compares MuJoCo's warning counters as bytes
  (docs/motion.md, "env.step, the runner and MuJoCo's own step").
"""

import collections

from dm_control.rl import control
from dm_env import specs
import numpy as np

from robowriter_dmc import dm_control_compat


class WritingEnvironment(dm_control_compat.QuickObservationEnvironment):
  """A `composer.Environment` that can also flatten its observations.

  With `flat_observation=True` it is a `FlatWritingEnvironment`, which
  flattens each timestep's: this class's own steps are composer's (quicker,
  `dm_control_compat.QuickObservationEnvironment`), with nothing between.

  Args:
    task: the `WritingTask`.
    flat_observation: if True, observations are one flat float64 array
      under the key "observations" (`control.FLAT_OBSERVATION_KEY`).
    **kwargs: `composer.Environment`'s own keyword arguments.
  """

  def __new__(cls, task=None, flat_observation=False, **kwargs):
    del task, kwargs
    if flat_observation and cls is WritingEnvironment:
      cls = FlatWritingEnvironment
    return super().__new__(cls)

  def __init__(self, task, flat_observation=False, **kwargs):
    self._flat_observation = bool(flat_observation)
    super().__init__(task, **kwargs)


class FlatWritingEnvironment(WritingEnvironment):
  """A `WritingEnvironment` whose observations are one flat float64 vector, the suite's way."""

  def reset(self):
    return self._flatten(super().reset())

  def step(self, action):
    return self._flatten(super().step(action))

  def observation_spec(self):
    spec = super().observation_spec()
    size = sum(int(np.prod(s.shape)) for s in spec.values())
    return collections.OrderedDict(
        [(control.FLAT_OBSERVATION_KEY,
          specs.Array((size,), np.float64, name=control.FLAT_OBSERVATION_KEY))])

  def _flatten(self, timestep):
    return timestep._replace(observation=control.flatten_observation(timestep.observation))
