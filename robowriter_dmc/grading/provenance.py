"""Where a grade came from: the code that graded it, what it ran, and how it was confined.

Every report carries a `Provenance`: a run can be traced to the package's
version and git commit, the policy file's SHA-256, the task's kwargs and the
seed, and the sandbox and limits its policy ran under, so a regrade can be
made the same and a disputed grade checked.
"""

import dataclasses
import functools
import importlib.metadata
import os
import pathlib
import platform
import subprocess
from typing import Optional

_PACKAGE = "robowriter_dmc"
_GIT_TIMEOUT_S = 5.0


@dataclasses.dataclass(frozen=True)
class Provenance:
  """What graded a run, and what it ran.

  Attributes:
    package_version: robowriter_dmc's version.
    git_commit: the package's git commit when it runs from a checkout (with
      "+dirty" when the checkout has changes), else None.
    mujoco_version, dm_control_version, python_version: the simulator's.
    task: the task's name.
    task_kwargs: the kwargs it was loaded with (JSON-ready).
    seed: the environment's seed.
    policy: the policy's spec, or None (the built-in controller).
    policy_sha256: the policy file's SHA-256, or None (none, or a module).
    sandbox: "strict", "process" or "none" (see `sandbox`), or None for no
      policy.
    limits: the sandbox's limits (`sandbox.Limits.as_dict()`), or None.
  """
  package_version: str
  git_commit: Optional[str]
  mujoco_version: str
  dm_control_version: str
  python_version: str
  task: str
  task_kwargs: dict
  seed: Optional[int]
  policy: Optional[str] = None
  policy_sha256: Optional[str] = None
  sandbox: Optional[str] = None
  limits: Optional[dict] = None

  def as_dict(self):
    return dataclasses.asdict(self)


def of_run(task, task_kwargs, seed, policy=None, policy_sha256=None, sandbox=None, limits=None):
  """The `Provenance` of a run made here, now (arguments as `Provenance`'s)."""
  return Provenance(package_version=_version(_PACKAGE), git_commit=git_commit(),
                    mujoco_version=_version("mujoco"), dm_control_version=_version("dm_control"),
                    python_version=platform.python_version(), task=task,
                    task_kwargs=dict(task_kwargs), seed=seed, policy=policy,
                    policy_sha256=policy_sha256, sandbox=sandbox, limits=limits)


def _version(distribution):
  try:
    return importlib.metadata.version(distribution)
  except importlib.metadata.PackageNotFoundError:
    return "unknown"


@functools.lru_cache(maxsize=None)
def git_commit():
  """The package checkout's HEAD commit ("+dirty" if changed), or None outside a checkout."""
  folder = pathlib.Path(__file__).resolve().parents[2]
  if not (folder / ".git").exists():
    return None
  try:
    head = subprocess.run(["git", "-C", str(folder), "rev-parse", "HEAD"], capture_output=True,
                          text=True, timeout=_GIT_TIMEOUT_S, env=dict(os.environ, LC_ALL="C"))
    if head.returncode:
      return None
    status = subprocess.run(["git", "-C", str(folder), "status", "--porcelain",
                             "--untracked-files=no"], capture_output=True, text=True,
                            timeout=_GIT_TIMEOUT_S)
  except (OSError, subprocess.TimeoutExpired):
    return None
  return head.stdout.strip() + ("+dirty" if status.stdout.strip() else "")
