"""The admittance that holds the pen's force: it seeks, backs off, and keeps what it learned."""

from hypothesis import given
from hypothesis import strategies as st
import numpy as np
import pytest

from robowriter_dmc.control import force

_STEP_S = 0.002


def _controller(**kwargs):
  return force.NormalForceController(setpoint_n=1.0, stiffness_npm=200.0, step_s=_STEP_S,
                                     **kwargs)


def test_at_the_setpoint_it_presses_the_springs_share():
  controller = _controller()
  for _ in range(100):
    depth = controller.depth(1.0, pen_down=True)
  assert depth == pytest.approx(1.0 / 200.0)


# The module's limit on how fast the correction's rate changes (no attribute), m/s per step.
_MOST_PER_STEP = force._RATE_ACCEL_MPS2 * _STEP_S  # noqa: SLF001


def _rates(controller, forces, **kwargs):
  """(N,) the correction's rate over each of `forces`' steps, m/s."""
  rates = []
  for force_n in forces:
    before = controller.correction_m
    controller.depth(force_n, **kwargs)
    rates.append((controller.correction_m - before) / _STEP_S)
  return np.array(rates)


def test_without_contact_it_seeks_the_surface_gently_then_fast_and_never_steps_its_speed():
  controller = _controller(max_correction_m=1.0)  # no bound reached here
  gentle = 1.0 / controller.damping_nspm  # F*/b
  # A bounce's few steps free: toward the admittance's pace. The count is the module's.
  grace_steps = force._SEEK_AFTER_STEPS  # noqa: SLF001
  rates = _rates(controller, [0.0] * grace_steps, pen_down=True)
  np.testing.assert_allclose(rates, np.minimum(gentle, _MOST_PER_STEP * np.arange(1, 6)))
  rates = _rates(controller, [0.0] * 60, pen_down=True)  # still none: a guarded move toward it
  assert rates[-1] == pytest.approx(controller.seek_mps)
  assert np.abs(np.diff(rates)).max() <= _MOST_PER_STEP * (1 + 1e-9)
  # Touching (the free count starts again), then free: back down, at the same limit, to the
  # admittance's pace over the touch and this step (0.5 N: half of it), then its own.
  rates = _rates(controller, [1.0] + [0.0] * 60, pen_down=True)
  assert np.abs(np.diff(rates)).max() <= _MOST_PER_STEP * (1 + 1e-9)
  assert rates[-1] == pytest.approx(controller.seek_mps)  # free again past the grace: a seek


def test_an_impact_backs_it_off_no_faster_than_it_seeks():
  controller = _controller()
  rates = _rates(controller, [400.0] * 40, pen_down=True)
  np.testing.assert_allclose(rates, -np.minimum(1.0 / controller.damping_nspm,
                                                _MOST_PER_STEP * np.arange(1, 41)))


def test_pen_up_and_free_it_holds_what_it_learned():
  controller = _controller()
  for _ in range(20):
    controller.depth(0.0, pen_down=True)
  for _ in range(60):  # the seek slows to rest, at the limit, then it holds
    controller.depth(0.0, pen_down=False)
  learned = controller.correction_m
  for _ in range(20):
    controller.depth(0.0, pen_down=False)
  assert controller.correction_m == learned
  for _ in range(2):  # touching on the way down: it adapts (from the second step, over two)
    controller.depth(2.0, pen_down=False)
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


def _press_on_a_surface_lower_than_planned(surface_m, press_on, steps=200):
  """A quasi-static holder on a spring nib over a surface `surface_m` past the planned one.

  Returns the force (N) at each step, from the first stroke's start.
  """
  controller, forces, force_n = _controller(), [], 0.0
  for _ in range(steps):
    depth = controller.depth(force_n, pen_down=True, spring_n=force_n if press_on else None)
    force_n = 200.0 * max(0.0, depth - surface_m)
    forces.append(force_n)
  return forces


@pytest.mark.parametrize("surface_m", [0.006, 0.01, 0.014])
def test_a_seek_presses_on_through_the_touch_to_the_band(surface_m):
  forces = _press_on_a_surface_lower_than_planned(surface_m, press_on=True)
  touch = next(i for i, f in enumerate(forces) if f > force.TOUCH_FORCE_N)
  in_band = next(i for i, f in enumerate(forces) if f >= 0.7)
  alone = _press_on_a_surface_lower_than_planned(surface_m, press_on=False)
  in_band_alone = next(i for i, f in enumerate(alone) if f >= 0.7)
  assert in_band - touch <= 20  # within 40 ms of the touch, braking at 3 m/s^2 ...
  assert in_band_alone >= in_band  # ... no later than with the seek ended at the touch
  assert max(forces) <= 1.3
  assert forces[-1] == pytest.approx(1.0, abs=0.01)  # then the admittance holds the setpoint


def test_once_pressed_on_it_does_not_seek_again_while_touching():
  controller = _controller()
  for _ in range(10):  # free: seeking
    controller.depth(0.0, pen_down=True, spring_n=0.0)
  controller.depth(0.9, pen_down=True, spring_n=0.9)  # touched, the spring past 0.8 of 1 N
  rates = _rates(controller, [1.5] * 40, pen_down=True, spring_n=0.5)  # pressed too hard:
  assert np.all(np.diff(rates) <= 1e-12) and np.all(rates[-20:] < 0)  # it backs off, and keeps on


@pytest.mark.parametrize("degrees", [0.0, 30.0, 48.0])
def test_at_an_angle_to_the_normal_it_presses_along_the_pen_and_learns_no_surface_error(degrees):
  # The holder presses along the pen, at an angle to the normal (a level pen round a mug): the
  # nib's spring carries the normal force's share cos(angle) along the pen. A quasi-static
  # nib on the planned surface, the unpressed nib's end at it: the spring's travel is the depth.
  along = np.cos(np.radians(degrees))
  controller, normal_n, spring_n = _controller(), 0.0, 0.0
  for _ in range(300):
    depth = controller.depth(normal_n, pen_down=True, spring_n=spring_n, along=along)
    spring_n = 200.0 * max(0.0, depth)
    normal_n = spring_n / along
  assert normal_n == pytest.approx(1.0, abs=1e-6)
  assert depth == pytest.approx(along / 200.0)  # the spring's share, along the pen ...
  assert controller.correction_m == pytest.approx(0.0, abs=1e-7)  # ... the surface as planned


def test_a_force_that_alternates_at_the_steps_rate_drives_no_correction():
  # A contact that is there one step and not the next (the nib's on a mug's flank chattered
  # so, 0 and 3 N): the admittance cannot act at the step's rate, and must not drive it on.
  controller = _controller()
  for _ in range(10):
    controller.depth(1.0, pen_down=True)
  corrections = []
  for k in range(40):
    controller.depth(0.0 if k % 2 == 0 else 2.0, pen_down=True)
    corrections.append(controller.correction_m)
  gentle = _STEP_S * 1.0 / controller.damping_nspm
  # The first step over 1 N and 0 N: toward half the pace, as fast as the rate may change.
  assert corrections[0] == pytest.approx(min(0.5 * gentle, _MOST_PER_STEP * _STEP_S))
  assert np.ptp(corrections[1:]) == 0.0
