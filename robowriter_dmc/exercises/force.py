"""Exercise: one step of the pen's admittance.

    e <- clip(e + clip(F* - F, -F*, F*) dt / b, -bound, bound)
"""

import numpy as np

from robowriter_dmc.control import force as force_lib
from robowriter_dmc.exercises import checking

_TOLERANCE_M = 1e-12


def _cases():
  """(correction m, force N, setpoint N, damping N s/m, step s, bound m, what it is).

  All of them touching.
  """
  yield 0.0, 0.6, 1.0, 10.0, 0.002, 0.015, "too light a touch"
  yield 0.002, 1.4, 1.0, 10.0, 0.002, 0.015, "pressing too hard"
  yield -0.003, 1.0, 1.0, 10.0, 0.002, 0.015, "the setpoint held"
  yield 0.001, 9.0, 1.0, 10.0, 0.002, 0.015, "a landing's spike of 9 N"
  yield 0.0149, 0.1, 1.0, 10.0, 0.002, 0.015, "a correction at its bound"
  yield 0.004, 0.9, 2.0, 30.0, 0.004, 0.015, "another setpoint, damping and step"
  rng = np.random.default_rng(7)
  for _ in range(20):
    setpoint = float(rng.uniform(0.5, 2.0))
    yield (float(rng.uniform(-0.01, 0.01)), float(rng.uniform(0.06, 3.0 * setpoint)), setpoint,
           float(rng.uniform(3.0, 30.0)), 0.002, 0.012, "a random touching step")


def reference_step(correction_m, force_n, setpoint_n, damping_nspm, step_s, bound_m):
  """One touching step of the package's own admittance law (`force.admittance_rate_mps`, what
  `force.NormalForceController` follows; it also limits how fast that rate may change)."""
  rate = force_lib.admittance_rate_mps(force_n, setpoint_n, damping_nspm)
  return min(max(correction_m + rate * step_s, -bound_m), bound_m)


def check_admittance_step(step):
  """Checks a student's admittance step for the pen's force.

  Args:
    step: function (correction_m, force_n, setpoint_n, damping_nspm, step_s,
      bound_m) -> the new correction, m: how far past the planned surface the
      pen should now press, learned from the measured force while touching.

  Returns:
    A `Verdict`.
  """
  def check():
    for e, force_n, setpoint_n, damping, step_s, bound, what in _cases():
      got = float(checking.as_array(checking.call(step, e, force_n, setpoint_n, damping, step_s,
                                                  bound), (), "your new correction"))
      expected = reference_step(e, force_n, setpoint_n, damping, step_s, bound)
      if abs(got - expected) > _TOLERANCE_M:
        raise checking.Failed(
            f"for {what} (e = {1e3 * e:.4g} mm, F = {force_n:.4g} N, F* = {setpoint_n:.4g} N, "
            f"b = {damping:.4g} N s/m, dt = {1e3 * step_s:.4g} ms, bound {1e3 * bound:.4g} mm) "
            f"your new correction is {1e3 * got:.6g} mm, expected {1e3 * expected:.6g} mm"
            + _hint(e, force_n, setpoint_n, damping, step_s, bound, got))
    return ("the correction moves at (F* - F) / b, the error clipped at +-F* and the correction "
            "at its bound, on too light, too hard, spiking and bounded touches")
  return checking.run("admittance step", check)


def _hint(e, force_n, setpoint_n, damping, step_s, bound, got):
  error = setpoint_n - force_n
  unclipped = e + error * step_s / damping
  if np.isclose(got, e - error * step_s / damping, rtol=0, atol=_TOLERANCE_M):
    return (": the sign is turned round; a force below the setpoint should press deeper "
            "(the correction grows)")
  if np.isclose(got, unclipped, rtol=0, atol=_TOLERANCE_M):
    if abs(error) > setpoint_n:
      return ": clip the force error at +-F* first, so a landing's spike does not throw the pen off"
    return ": keep the correction within +-bound"
  if np.isclose(got, e + error / damping, rtol=0, atol=_TOLERANCE_M):
    return ": (F* - F) / b is a rate, m/s; multiply it by the step dt"
  return ""
