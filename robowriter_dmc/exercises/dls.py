"""Exercise: one damped-least-squares step, dq = J^T (J J^T + lambda^2 I)^-1 e."""

import numpy as np

from robowriter_dmc.exercises import checking

_RELATIVE_TOLERANCE = 1e-6


def _cases():
  """(jacobian, error, damping): well-conditioned, near-singular and rank-deficient."""
  rng = np.random.default_rng(2)
  for rows, kind, damping in ((3, "random", 0.1), (5, "random", 0.1), (3, "near_singular", 0.1),
                              (3, "rank_deficient", 0.05), (5, "random", 0.01),
                              (3, "random", 0.0)):
    jacobian = rng.normal(size=(rows, 6))
    if kind == "near_singular":
      jacobian[2] = jacobian[1] + 1e-4 * rng.normal(size=6)
    elif kind == "rank_deficient":
      jacobian[2] = 2.0 * jacobian[1]
    yield jacobian, rng.normal(size=rows), damping, kind


def reference_step(jacobian, error, damping):
  """dq = J^T (J J^T + damping^2 I)^-1 e."""
  gram = jacobian @ jacobian.T + damping**2 * np.eye(len(jacobian))
  return jacobian.T @ np.linalg.solve(gram, error)


def check_dls_step(step):
  """Checks a student's damped-least-squares step.

  Args:
    step: function (jacobian (m, 6), error (m,), damping) -> (6,) joint
      velocities that move the task by `error` in the least-squares sense,
      with `damping` keeping them bounded near singularities.

  Returns:
    A `Verdict`.
  """
  def check():
    for jacobian, error, damping, kind in _cases():
      dq = checking.as_array(checking.call(step, jacobian.copy(), error.copy(), damping), (6,),
                             "your dq (one velocity per joint)")
      expected = reference_step(jacobian, error, damping)
      where = f"for a {kind.replace('_', '-')} {jacobian.shape[0]}x6 Jacobian, damping {damping:g}"
      if float((jacobian @ dq) @ error) < 0:
        raise checking.Failed(f"{where}, your step moves the tip away from the target "
                              "(J dq points against the error)")
      scale = np.abs(expected).max()
      if np.abs(dq - expected).max() > _RELATIVE_TOLERANCE * max(scale, 1.0):
        raise checking.Failed(f"{where}, your dq is {checking.describe(dq)}, expected "
                              f"{checking.describe(expected)}" + _hint(jacobian, error, dq))
    return ("dq matches J^T (J J^T + lambda^2 I)^-1 e on well-conditioned, near-singular and "
            "rank-deficient Jacobians")
  return checking.run("damped least squares", check)


def _hint(jacobian, error, dq):
  if np.allclose(dq, np.linalg.pinv(jacobian) @ error, rtol=1e-6, atol=1e-9):
    return ": that is the plain pseudo-inverse; add lambda^2 I inside the inverse"
  if np.allclose(dq, jacobian.T @ error, rtol=1e-6, atol=1e-9):
    return ": that is the Jacobian transpose; the step needs (J J^T + lambda^2 I)^-1 too"
  return ""


def check_manipulability(manipulability):
  """Checks a student's Yoshikawa manipulability, w = sqrt(det(J J^T)).

  Args:
    manipulability: function (jacobian (m, 6)) -> w, how far the arm is from
      a singularity (0 at one): the volume of the ellipsoid of tip velocities
      that unit joint speeds reach.

  Returns:
    A `Verdict`.
  """
  def check():
    for jacobian, _, _, kind in _cases():
      if kind == "rank_deficient":  # det(J J^T) rounds to +-1e-30 there: no fair answer
        continue
      w = float(checking.as_array(checking.call(manipulability, jacobian.copy()), (),
                                  "your manipulability"))
      expected = float(np.sqrt(max(np.linalg.det(jacobian @ jacobian.T), 0.0)))
      if abs(w - expected) > 1e-6 * max(expected, 1.0):
        hint = ""
        if np.isclose(w, np.linalg.det(jacobian @ jacobian.T)):
          hint = ": that is det(J J^T); the manipulability is its square root"
        elif np.isclose(w, 0.0, atol=1e-9) and expected > 1e-6:
          hint = ": det(J^T J) is 0 for every arm with more joints than task rows; use J J^T"
        raise checking.Failed(f"for a {kind.replace('_', '-')} {jacobian.shape[0]}x6 Jacobian your "
                              f"manipulability is {w:.6g}, expected {expected:.6g}{hint}")
    return "w matches sqrt(det(J J^T)) on well-conditioned and near-singular Jacobians"
  return checking.run("manipulability", check)
