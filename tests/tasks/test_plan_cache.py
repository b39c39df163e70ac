"""A task loaded again with the same options reuses its plan; anything that changes it replans."""

import numpy as np
import pytest

import robowriter_dmc
from robowriter_dmc import runner
from robowriter_dmc.tasks import plan_cache
from tests import svgs


@pytest.fixture(autouse=True)
def _no_kept_plans():
  plan_cache.clear()
  yield
  plan_cache.clear()


def _load(task_name="plane_text", **task_kwargs):
  return robowriter_dmc.load(task_name, task_kwargs=dict(dict(text="Hi"), **task_kwargs))


def test_the_same_options_share_one_plan_and_write_the_same_trajectory():
  first, second = _load(), _load()
  assert second.task.plan is first.task.plan
  for env in (first, second):
    runner.run_episode(env)
  np.testing.assert_array_equal(first.task.tip_record()["tip"], second.task.tip_record()["tip"])
  # A shared plan is read-only, so that no task changes another's.
  with pytest.raises(ValueError, match="read-only"):
    first.task.plan.moves[1].points[0, 0] = 1.0


@pytest.mark.parametrize("changed", [dict(text="Ho"), dict(pen="normal"), dict(timing="minjerk"),
                                     dict(height=0.03)])
def test_a_changed_option_plans_again(changed):
  assert _load(**changed).task.plan is not _load().task.plan


def test_another_surface_or_pen_model_plans_again():
  plane = _load()
  assert _load("sphere_text").task.plan is not plane.task.plan
  assert _load(pen="brush").task.plan is not plane.task.plan  # another tool, another tip


def test_a_drawing_changed_on_disk_plans_again(tmp_path):
  path = tmp_path / "drawing.svg"
  path.write_text(svgs.TINY)
  before = robowriter_dmc.load("plane_drawing", task_kwargs=dict(svg=str(path),
                                                                 height=svgs.TINY_HEIGHT_M))
  path.write_text(svgs.TINY.replace("<circle", "<circle transform='translate(1 0)'"))
  after = robowriter_dmc.load("plane_drawing", task_kwargs=dict(svg=str(path),
                                                                height=svgs.TINY_HEIGHT_M))
  assert after.task.plan is not before.task.plan
  assert not np.array_equal(after.task.plan.pen_down_polylines()[0],
                            before.task.plan.pen_down_polylines()[0])


def test_only_the_latest_plans_are_kept():
  made = []

  def make(i):
    made.append(i)
    return _FakePlan()

  for i in range(plan_cache.MAX_PLANS + 1):
    plan_cache.planned(i, lambda i=i: make(i))
  plan_cache.planned(plan_cache.MAX_PLANS, lambda: make("again"))  # kept: not made again
  plan_cache.planned(0, lambda: make("evicted"))  # the oldest: made again
  assert made == [*range(plan_cache.MAX_PLANS + 1), "evicted"]


class _FakePlan:
  moves = ()
