"""A class at once: every roster row run into its own bundle, then a summary and a gallery.

Each row is `robowriter run` in a process of its own, so a student's policy
that hangs (past `row_timeout_s`) or kills its process fails its row only.
A row runs into a hidden `DIR/.partial-ID-*` folder that is renamed to
`DIR/ID` when the run is over, with `row.json` (the row's result) inside: a
folder named after an id is always whole. Run the batch again after an
interruption and it keeps the finished rows whose roster row is unchanged,
clears what was half-written and runs the rest. `DIR/summary.csv` and
`DIR/index.html` are rewritten after every row. With a rubric every row's run
is graded by it, and a changed rubric regrades the rows. Every row that ran
has Gradescope's `DIR/ID/results.json` (an error's: no points, the reason).

With a Dask address the rows run on the cluster's workers instead (each
needs robowriter_dmc installed); their bundles come back to this machine.
"""

import concurrent.futures
import dataclasses
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from typing import Optional

import psutil
import tqdm

from robowriter_dmc.grading import bundle
from robowriter_dmc.grading import checks as checks_lib
from robowriter_dmc.grading import gallery
from robowriter_dmc.grading import gradescope
from robowriter_dmc.grading import sandbox as sandbox_lib
from robowriter_dmc.grading import summary as summary_lib
from robowriter_dmc.rendering import files as files_lib

DEFAULT_ROW_TIMEOUT_S = 600.0
_PARTIAL = ".partial-"
# The files of a row's bundle its result links (the gallery's and the summary's), by role.
_LINKED = ("picture", "paper", "page", "video", "report", "results")


@dataclasses.dataclass(frozen=True)
class RowResult:
  """One roster row's result, as DIR/ID/row.json has it.

  Attributes:
    id: the row's id.
    task: its task.
    text: what it writes ("" for the task's default).
    policy: its policy ("MODULE:FUNCTION"), or None.
    status: "passed", "failed" or "error" (the run gave no report).
    error: a one-line reason (an error, or an episode that ended early or
      at its time limit), or None.
    wall_s: the wall-clock seconds the row's run took, or None (not run).
    grade: the run's `checks.Grade`, or None for an error.
    files: its bundle's files, by role ("picture", "paper", "page",
      "video", "report", "results"), as paths relative to DIR.
    report: the run's `bundle.Report`, or None for an error.
    spec: what decided the result (`roster.Row.spec()`).
  """
  id: str
  task: str
  text: str
  policy: Optional[str]
  status: str
  error: Optional[str]
  wall_s: Optional[float]
  grade: Optional[checks_lib.Grade]
  files: dict
  report: Optional[bundle.Report]
  spec: dict

  @property
  def passed(self):
    """Whether the run passed every check."""
    return self.status == "passed"

  @property
  def score(self):
    """The points it earned, or None for an error."""
    return None if self.grade is None else self.grade.score

  @property
  def max_score(self):
    """The points it could earn, or None for an error."""
    return None if self.grade is None else self.grade.max_score

  @property
  def checks(self):
    """Its `checks.Check`s (none for an error)."""
    return () if self.grade is None else self.grade.checks

  def to_json(self):
    """The row's result, a JSON-ready dict (row.json)."""
    return dict(id=self.id, task=self.task, text=self.text, policy=self.policy,
                status=self.status, passed=self.passed, error=self.error, wall_s=self.wall_s,
                score=self.score, max_score=self.max_score,
                checks=[c.to_json() for c in self.checks], files=dict(self.files),
                report={} if self.report is None else self.report.to_json(), spec=self.spec)

  @classmethod
  def from_json(cls, data):
    """A row's result read back from its row.json (`to_json()`'s dict).

    Raises:
      KeyError, TypeError: `data` is not a row's result.
    """
    return cls(id=data["id"], task=data["task"], text=data["text"], policy=data["policy"],
               status=data["status"], error=data["error"], wall_s=data["wall_s"],
               grade=None if data["score"] is None else checks_lib.Grade.from_json(data),
               files=data["files"],
               report=bundle.Report.from_json(data["report"]) if data["report"] else None,
               spec=data["spec"])


@dataclasses.dataclass(frozen=True)
class RowOutcome:
  """What a row's run left.

  Attributes:
    work_dir: the folder it ran into.
    report: its `bundle.Report` if the run finished, else None.
    error: a one-line reason, or None.
    wall_s: the wall-clock seconds it took, or None (a lost Dask worker's).
  """
  work_dir: Optional[str]
  report: Optional[bundle.Report]
  error: Optional[str]
  wall_s: Optional[float]


def run(rows, out_dir, *, jobs=1, row_timeout_s=DEFAULT_ROW_TIMEOUT_S, video=True,
        dask_address=None, quiet=False, sandbox="strict", trust_policies=False, limits=None,
        rubric=None):
  """Runs the rows and writes DIR/ID bundles, DIR/summary.csv and DIR/index.html.

  Args:
    rows: `roster.Row`s (from `roster.read`).
    out_dir: DIR.
    jobs: rows run at once on this machine (ignored with `dask_address`).
    row_timeout_s: wall-clock seconds a row may take before it is stopped.
    video: write each run's video (the gallery links it).
    dask_address: a Dask scheduler's address, to run the rows there.
    quiet: no progress bar (there is none when stderr is not a terminal).
    sandbox: where the rows' policies run, "strict" or "process" (see
      `sandbox`); "none" imports each into its row's grading process, and
      takes `trust_policies`.
    trust_policies: allow `sandbox="none"`.
    limits: the rows' policies' `sandbox.Limits`; None for the defaults.
    rubric: a `rubric.Rubric` every row's run is graded by, or None for the
      brief's limits.

  Returns:
    The `RowResult` of every row, in roster order.

  Raises:
    ValueError: bad arguments, before any row runs.
  """
  if sandbox not in sandbox_lib.SANDBOXES:
    raise ValueError(f"the sandbox must be one of {', '.join(sandbox_lib.SANDBOXES)}, got "
                     f"{sandbox!r}")
  if sandbox == "none" and not trust_policies:
    raise ValueError("--sandbox none imports every student's policy into the process that "
                     "grades it, where it can change its own grade: pass --trust-policies "
                     "if you trust them all, or use --sandbox strict or process")
  if not (isinstance(jobs, int) and jobs >= 1):
    raise ValueError(f"jobs must be a whole number >= 1, got {jobs!r}")
  if not row_timeout_s > 0:
    raise ValueError(f"the row timeout must be positive seconds, got {row_timeout_s!r}")
  if rubric is not None:  # each row's run gets it, and its digest is in each row's spec
    rows = [dataclasses.replace(row, rubric=rubric) for row in rows]
  runner = _DaskRows(dask_address) if dask_address else _LocalRows(jobs)
  os.makedirs(out_dir, exist_ok=True)
  _remove_partial(out_dir)  # what an interrupted batch left half-written
  results = {row.line: _result(row, row.error) if row.error else _kept_result(row, out_dir)
             for row in rows}
  to_run = [row for row in rows if results[row.line] is None]
  progress = tqdm.tqdm(total=len(rows), initial=len(rows) - len(to_run), unit="row",
                       disable=quiet or not sys.stderr.isatty())

  def publish():
    ordered = [results[row.line] for row in rows if results[row.line] is not None]
    summary_lib.write_csv(os.path.join(out_dir, "summary.csv"), ordered)
    gallery.write(os.path.join(out_dir, "index.html"), ordered,
                  title=f"Class gallery: {os.path.basename(os.path.abspath(out_dir))}")

  publish()
  try:
    confinement = (sandbox, limits or sandbox_lib.Limits())
    for row, outcome in runner.run(to_run, out_dir, row_timeout_s, video, confinement):
      results[row.line] = _publish_row(row, outcome, out_dir)
      progress.update()
      publish()
  finally:
    runner.close()
    progress.close()
    _remove_partial(out_dir)
  return [results[row.line] for row in rows]


def _remove_partial(out_dir):
  for name in os.listdir(out_dir):
    if name.startswith(_PARTIAL):
      shutil.rmtree(os.path.join(out_dir, name), ignore_errors=True)


def _kept_result(row, out_dir):
  """The row's earlier result if it finished with the same spec, else None."""
  if row.error:
    return None
  try:
    with open(os.path.join(out_dir, row.id, bundle.file_name(row.task, "row")),
              encoding="utf-8") as f:
      kept = RowResult.from_json(json.load(f))
  except (OSError, ValueError, KeyError, TypeError):  # none, half-written or not a row's
    return None
  return kept if kept.status in ("passed", "failed") and kept.spec == row.spec() else None


def _result(row, error, wall_s=None, report=None, files=None):
  """The row's `RowResult`: its run's, from its report, or an error's without one."""
  status = "error" if report is None else "passed" if report.passed else "failed"
  return RowResult(id=row.id, task=row.task, text=row.text, policy=row.policy, status=status,
                   error=error, wall_s=wall_s, grade=None if report is None else report.grade,
                   files=files or {}, report=report, spec=row.spec())


def _publish_row(row, outcome, out_dir):
  """Moves a finished row's folder into place as DIR/ID and returns its `RowResult`."""
  work_dir = outcome.work_dir
  if outcome.report is None:
    gradescope.save(gradescope.error_results(outcome.error), work_dir)
  present = os.listdir(work_dir)
  linked = _LINKED if outcome.report else ("results",)  # an error's other files are not whole
  files = {role: f"{row.id}/{bundle.file_name(row.task, role)}" for role in linked
           if bundle.file_name(row.task, role) in present}
  result = _result(row, outcome.error, outcome.wall_s, outcome.report, files)
  files_lib.save_json(result.to_json(), os.path.join(work_dir, bundle.file_name(row.task, "row")))
  files_lib.make_public(work_dir, 0o777)  # mkdtemp makes it private
  final = os.path.join(out_dir, row.id)
  if os.path.exists(final):
    shutil.rmtree(final)
  os.rename(work_dir, final)
  return result


def run_row(row, work_dir, row_timeout_s, video, render_threads=None,
            confinement=("strict", sandbox_lib.Limits())):
  """Runs one row's `robowriter run` into `work_dir` in a process of its own.

  Args:
    row: a `roster.Row` without an error.
    work_dir: the folder to run into.
    row_timeout_s: wall-clock seconds before the run is stopped.
    video: write the run's video.
    render_threads: threads for Mesa's CPU renderer (LP_NUM_THREADS), unless
      the environment sets them; None leaves Mesa's default (every core).
    confinement: (sandbox, limits): where the row's policy runs (one of
      `sandbox.SANDBOXES`), and its `sandbox.Limits`.

  Returns:
    Its `RowOutcome`.
  """
  command = [sys.executable, "-m", "robowriter_dmc.cli", "run", row.task, "--out", work_dir,
             "--quiet", *row.run_arguments(), *(["--video"] if video else []),
             *(["--sandbox", confinement[0], "--limits", confinement[1].to_text()]
               if row.policy else [])]
  environment = dict(os.environ)
  environment.setdefault("MUJOCO_GL", "egl")
  environment.setdefault("PYOPENGL_PLATFORM", environment["MUJOCO_GL"])
  if render_threads:
    environment.setdefault("LP_NUM_THREADS", str(render_threads))
  started = time.monotonic()
  process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             text=True, env=environment)
  _RUNNING.add(process)
  try:
    _, stderr = process.communicate(timeout=row_timeout_s)
    timed_out = False
  except subprocess.TimeoutExpired:
    _kill_tree(process)
    _, stderr = process.communicate()
    timed_out = True
  finally:
    _RUNNING.discard(process)
  wall_s = round(time.monotonic() - started, 2)
  report_path = os.path.join(work_dir, bundle.file_name(row.task, "report"))
  report = None
  if timed_out:
    error = f"stopped after {row_timeout_s:g} s without a result (the row timeout)"
  elif process.returncode < 0:
    error = f"the run's process was killed by {signal.Signals(-process.returncode).name}"
  elif process.returncode in (0, 1) and os.path.exists(report_path):
    with open(report_path, encoding="utf-8") as f:
      report = bundle.Report.from_json(json.load(f))
    error = _problem(report)
  else:
    lines = [line for line in stderr.splitlines() if line.strip()]
    reason = next((line for line in reversed(lines) if line.startswith("robowriter: ")), None)
    error = (reason[len("robowriter: "):] if reason else
             f"the run failed (exit {process.returncode}): "
             f"{lines[-1] if lines else 'no message'}")
  return RowOutcome(work_dir, report, error, wall_s)


def _problem(report):
  """Why a run that gave its report did not finish well, or None."""
  if report.figures.fault:
    return f"the episode ended early: {report.figures.fault}"
  if report.terminated is False:
    return "the episode hit its time limit before the arm was back and still"
  return None


_RUNNING = set()  # the row processes under way, stopped if the batch is


def _kill_tree(process):
  """Kills a row's process and what it started (ffmpeg)."""
  try:
    victims = psutil.Process(process.pid).children(recursive=True)
  except psutil.NoSuchProcess:
    victims = []
  for victim in [process] + victims:
    try:
      victim.kill()
    except (psutil.NoSuchProcess, ProcessLookupError):
      pass


class _LocalRows:
  """Runs rows on this machine, `jobs` at a time."""

  def __init__(self, jobs):
    self._pool = concurrent.futures.ThreadPoolExecutor(jobs)
    # Rows at once share the cores: each renders on its share of them.
    self._render_threads = max(1, (os.cpu_count() or 1) // jobs) if jobs > 1 else None

  def run(self, rows, out_dir, row_timeout_s, video, confinement):
    def run_here(row):
      work_dir = tempfile.mkdtemp(prefix=f"{_PARTIAL}{row.id}-", dir=out_dir)
      return run_row(row, work_dir, row_timeout_s, video, self._render_threads, confinement)

    futures = {self._pool.submit(run_here, row): row for row in rows}
    for future in concurrent.futures.as_completed(futures):
      yield futures[future], future.result()

  def close(self):
    self._pool.shutdown(wait=False, cancel_futures=True)
    for process in list(_RUNNING):
      _kill_tree(process)


def run_row_remotely(row, row_timeout_s, video, confinement):
  """`run_row` on a Dask worker, into the worker's temporary folder.

  Returns:
    (its `RowOutcome`, the folder's files: their contents by name).
  """
  with tempfile.TemporaryDirectory(prefix="robowriter-row-") as work_dir:
    outcome = run_row(row, work_dir, row_timeout_s, video, confinement=confinement)
    files = {}
    for name in os.listdir(work_dir):
      with open(os.path.join(work_dir, name), "rb") as f:
        files[name] = f.read()
  return outcome, files


def _refused(address, timeout_s=2.0):
  """Why a TCP scheduler address refuses a connection (a message), or None.

  Only for `tcp://host:port` and bare `host:port` addresses: nothing listening
  there is known at once. Other schemes (tls, inproc, a scheduler file's) are
  left to Dask's own client.
  """
  scheme, _, rest = address.rpartition("://")
  if scheme not in ("", "tcp"):
    return None
  host, _, port = rest.rpartition(":")
  if not host or not port.isdigit():
    return None
  try:
    socket.create_connection((host.strip("[]"), int(port)), timeout=timeout_s).close()
  except ConnectionRefusedError as error:
    return str(error)
  except OSError:  # unreachable, filtered or slow: the client says what it finds
    return None
  return None


class _DaskRows:
  """Runs rows on a Dask cluster's workers; their files are written here."""

  def __init__(self, address):
    try:
      import distributed  # the cluster extra's
    except ImportError as error:
      raise ValueError("--dask needs the dask and distributed packages "
                       "(pip install 'robowriter_dmc[cluster]')") from error
    self._distributed = distributed
    refused = _refused(address)
    if refused:  # at once, where the Client would retry for its whole timeout first
      raise ValueError(f"cannot reach the Dask scheduler at {address!r}: {refused}")
    try:
      self._client = distributed.Client(address, timeout=10)
    except (OSError, TimeoutError, ValueError) as error:
      raise ValueError(f"cannot reach the Dask scheduler at {address!r}: {error}") from error

  def run(self, rows, out_dir, row_timeout_s, video, confinement):
    futures = {self._client.submit(run_row_remotely, row, row_timeout_s, video, confinement,
                                   pure=False,
                                   key=f"robowriter-row-{row.line}-{row.id}"): row
               for row in rows}
    for future in self._distributed.as_completed(futures):
      row = futures[future]
      try:
        outcome, files = future.result()
      except Exception as error:  # whatever a worker raised fails its row alone
        # A worker lost with its row is that row's failure, not the batch's.
        outcome, files = RowOutcome(None, None, f"the Dask worker failed: {error}", None), {}
      work_dir = tempfile.mkdtemp(prefix=f"{_PARTIAL}{row.id}-", dir=out_dir)
      for name, data in files.items():
        with open(os.path.join(work_dir, os.path.basename(name)), "wb") as f:
          f.write(data)
      yield row, dataclasses.replace(outcome, work_dir=work_dir)

  def close(self):
    self._client.close()
