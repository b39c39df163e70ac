"""The admittance that holds the pen's force: it seeks, backs off, and keeps what it learned."""

from hypothesis import given
from hypothesis import strategies as st
import pytest

from robowriter_dmc.physical import force

_STEP_S = 0.002


def _controller(**kwargs):
  return force.NormalForceController(setpoint_n=1.0, stiffness_npm=200.0, step_s=_STEP_S,
                                     **kwargs)


def test_at_the_setpoint_it_presses_the_springs_share():
  controller = _controller()
  for _ in range(100):
    depth = controller.depth(1.0, pen_down=True)
  assert depth == pytest.approx(1.0 / 200.0)


def test_without_contact_it_seeks_the_surface_gently_then_fast():
  controller = _controller()
  gentle = _STEP_S * 1.0 / controller.damping_nspm  # F*/b a step
  for _ in range(force._SEEK_AFTER_STEPS):  # a bounce's few steps free: the admittance's pace
    controller.depth(0.0, pen_down=True)
  assert controller.correction_m == pytest.approx(force._SEEK_AFTER_STEPS * gentle)
  before = controller.correction_m
  for _ in range(20):  # still no surface: a guarded move toward it
    controller.depth(0.0, pen_down=True)
  assert controller.correction_m - before == pytest.approx(20 * _STEP_S * controller.seek_mps)
  controller.depth(1.0, pen_down=True)  # touching: the free count starts again
  after_touch = controller.correction_m
  controller.depth(0.0, pen_down=True)
  assert controller.correction_m - after_touch == pytest.approx(gentle)


def test_an_impact_backs_it_off_no_faster_than_it_seeks():
  controller = _controller()
  controller.depth(400.0, pen_down=True)
  assert controller.correction_m == pytest.approx(-_STEP_S * 1.0 / controller.damping_nspm)


def test_pen_up_and_free_it_holds_what_it_learned():
  controller = _controller()
  for _ in range(20):
    controller.depth(0.0, pen_down=True)
  learned = controller.correction_m
  for _ in range(20):
    controller.depth(0.0, pen_down=False)
  assert controller.correction_m == learned
  controller.depth(2.0, pen_down=False)  # touching on the way down: it adapts
  assert controller.correction_m < learned
  controller.reset()
  assert controller.correction_m == 0.0


@given(st.lists(st.floats(0.0, 1000.0), min_size=1, max_size=300), st.booleans())
def test_the_correction_stays_bounded(forces, pen_down):
  controller = _controller(max_correction_m=0.01)
  for value in forces:
    depth = controller.depth(value, pen_down)
    assert abs(controller.correction_m) <= 0.01
    assert depth == pytest.approx(1.0 / 200.0 + controller.correction_m)
