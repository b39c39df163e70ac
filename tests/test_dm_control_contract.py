"""dm_control's own `suite/suite_test.py`, from the installed dm_control, over the robowriter tasks.

The test module builds its parameters from `suite.ALL_TASKS` and
`suite.REWARD_VIZ` when it is imported; it is imported here with
`ALL_TASKS` narrowed to the robowriter domain (and restored at once), so its
tests run over our six tasks only, unchanged.

Our tasks are in `suite.NO_REWARD_VIZ` (they do not colour the scene by
reward), so the suite's `test_visualize_reward`, which runs over
`REWARD_VIZ` only, has no cases for them. absl refuses a parameter list
that is empty, so the module is imported with our tasks in its place, and
the cases that generates are taken out again below: not skipped, absent, as
in the suite's own run.
"""

import importlib
import sys
from unittest import mock

from dm_control import suite

import robowriter_dmc  # registers the domain
from robowriter_dmc import suite as robowriter_suite


def _import_suite_test():
  ours = tuple(t for t in suite.ALL_TASKS if t[0] == robowriter_suite.DOMAIN)
  assert len(ours) == len(robowriter_suite.ALL_TASKS) == 8, ours
  sys.modules.pop("dm_control.suite.suite_test", None)
  assert not set(ours) & set(suite.REWARD_VIZ)
  with mock.patch.object(suite, "ALL_TASKS", ours), mock.patch.object(suite, "REWARD_VIZ", ours):
    return importlib.import_module("dm_control.suite.suite_test")


_suite_test = _import_suite_test()
_NOT_OURS = [n for n in dir(_suite_test.SuiteTest) if n.startswith("test_visualize_reward")]
_RANDOMIZED = [n for n in dir(_suite_test.SuiteTest)
               if n.startswith("test_initial_state_is_randomized")]
_FIXED_START = ("the course brief fixes the start pose q = [0, -2.32, -1.38, -2.45, 1.57, 0]: "
                "every episode starts there, so two initial states are identical by design "
                "(with surface_jitter=True the surface moves each episode and the test holds)")


def _skipped(self):
  self.skipTest(_FIXED_START)


class TestRobowriterKeepsTheSuiteContract(_suite_test.SuiteTest):
  """Every test of dm_control's SuiteTest over our eight tasks; one skipped, as said below."""

  locals().update(dict.fromkeys(_NOT_OURS))  # REWARD_VIZ's cases: none of ours (see above)
  locals().update(dict.fromkeys(_RANDOMIZED, _skipped))  # the one test that contradicts the brief


def test_the_suite_test_ran_over_our_tasks_only():
  names = [n for n in dir(TestRobowriterKeepsTheSuiteContract)
           if n.startswith("test_task_conforms")]
  assert len(names) == 8 and len(_RANDOMIZED) == 8  # one per robowriter task
  # No task of ours claims reward visualisation, so that test has no cases here.
  assert _NOT_OURS and all(getattr(TestRobowriterKeepsTheSuiteContract, n) is None
                           for n in _NOT_OURS)
  assert all((robowriter_suite.DOMAIN, t) in suite.NO_REWARD_VIZ for t in robowriter_dmc.ALL_TASKS)


def _jittered(load):
  def jittered_load(domain_name, task_name, task_kwargs=None, **kwargs):
    return load(domain_name, task_name, dict(task_kwargs or {}, surface_jitter=True), **kwargs)
  return jittered_load


def test_with_surface_jitter_the_initial_state_is_randomized():
  """The skipped test, unchanged, with the surface drawn anew each episode: then it holds."""
  for name in _RANDOMIZED:
    case = _suite_test.SuiteTest(name)
    with mock.patch.object(suite, "load", _jittered(suite.load)):
      getattr(case, name)()
