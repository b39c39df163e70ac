"""A class at once: bad rows isolated, hung and dying policies stopped, a killed batch resumed."""

import csv
import json
import os
import signal
import subprocess
import sys
import time

import imageio.v2 as iio2
import psutil
import pytest

from robowriter_dmc import cli
from robowriter_dmc.grading import batch
from tests import browser

_BUNDLE = {"plane_text.png", "plane_text_overview.png", "plane_text_paper.png",
           "plane_text_joints.png", "plane_text_trajectory.npz", "plane_text_report.json",
           "plane_text.html", "results.json", "row.json"}

_POLICIES = {
    "still.py": "import numpy as np\n\ndef make(env):\n"
                "  return lambda timestep: np.zeros(env.action_spec().shape)\n",
    "hang.py": "import time\n\ndef make(env):\n  time.sleep(3600)\n",
    "stall.py": "import time\n\ndef make(env):\n  def policy(timestep):\n"
                "    time.sleep(3600)\n  return policy\n",
    "die.py": "import os, signal\n\ndef make(env):\n  os.kill(os.getpid(), signal.SIGKILL)\n",
}


def _roster(tmp_path, lines, header="id,task,text,policy"):
  for name, source in _POLICIES.items():
    (tmp_path / name).write_text(source)
  path = tmp_path / "class.csv"
  path.write_text("\n".join([header] + lines) + "\n", encoding="utf-8")
  return str(path)


def _summary(out):
  with open(out / "summary.csv", newline="", encoding="utf-8") as f:
    return {row["id"] + ":" + row["text"]: row for row in csv.DictReader(f)}


def _row_processes(out):
  """Row processes still running that write into `out`."""
  found = []
  for process in psutil.process_iter(["cmdline"]):
    command = " ".join(process.info["cmdline"] or [])
    if "robowriter_dmc.cli run" in command and str(out) in command:
      found.append(process)
  return found


def test_bad_rows_hung_and_dying_policies_fail_alone(tmp_path, capsys):
  out = tmp_path / "graded"
  roster = _roster(tmp_path, [
      "good,plane_text,Hi,",
      "still,plane_text,Hi,still.py:make",
      "hangs,plane_text,Hi,hang.py:make",
      "stalls,plane_text,Hi,stall.py:make",
      "dies,plane_text,Hi,die.py:make",
      "../escape,plane_text,Hi,",
      "good,plane_text,again,",
      "typo,plane_txt,Hi,",
      "snowman,plane_text,\u2603,",
      "noimport,plane_text,Hi,missing.py:make",
  ])
  before = set(os.listdir(tmp_path))
  code = cli.main(["batch", roster, "--out", str(out), "--jobs", "2", "--no-video",
                   "--row-timeout", "20", "--quiet",  # a row takes about 5 s here
                   "--limits", "step_timeout_s=2"])
  assert code == 1
  summary = _summary(out)
  status = {key: row["status"] for key, row in summary.items()}
  assert status == {"good:Hi": "passed", "still:Hi": "failed", "hangs:Hi": "error",
                    "stalls:Hi": "failed", "dies:Hi": "error", "../escape:Hi": "error",
                    "good:again": "error",
                    "typo:Hi": "error", "snowman:\u2603": "error", "noimport:Hi": "error"}
  errors = {key: row["error"] for key, row in summary.items()}
  assert "row timeout" in errors["hangs:Hi"] and "SIGKILL" in errors["dies:Hi"]
  assert "policy_timeout" in errors["stalls:Hi"] and "within 2 s" in errors["stalls:Hi"]
  hung = json.loads((out / "hangs" / "results.json").read_text())  # Gradescope's: no points
  assert hung["score"] == 0 and hung["tests"] == [] and "row timeout" in hung["output"]
  for name in ("good", "still", "stalls", "hangs", "dies"):  # passed, failed and errors
    written = (out / name / "row.json").read_text(encoding="utf-8")
    assert list(json.loads(written)) == ["id", "task", "text", "policy", "status", "passed",
                                         "error", "wall_s", "score", "max_score", "checks",
                                         "files", "report", "spec"]
    read_back = batch.RowResult.from_json(json.loads(written)).to_json()
    assert json.dumps(read_back, indent=2, ensure_ascii=False) + "\n" == written
  # An error row has no report, and links its Gradescope results.
  hung_row = json.loads((out / "hangs" / "row.json").read_text())
  assert hung_row["report"] == {} and hung_row["files"] == {"results": "hangs/results.json"}
  assert "not a plain name" in errors["../escape:Hi"] and "repeats" in errors["good:again"]
  assert "unknown task" in errors["typo:Hi"] and "no glyph" in errors["snowman:\u2603"]
  assert "cannot read the policy file" in errors["noimport:Hi"]
  assert summary["still:Hi"]["passed"] == "no" and summary["still:Hi"]["finished"] == "pass"
  assert summary["still:Hi"]["tracking_rms"] == "fail"
  assert float(summary["good:Hi"]["pen_down_line_error_rms_mm"]) < 0.3
  # Nothing outside DIR, nothing half-written inside it, no row process left running.
  assert set(os.listdir(tmp_path)) == before | {"graded"}
  assert not [n for n in os.listdir(out) if n.startswith(".")]
  assert set(os.listdir(out / "good")) == _BUNDLE
  assert set(os.listdir(out / "still")) == _BUNDLE | {"plane_text_policy_output.txt"}
  assert "escape" not in " ".join(os.listdir(out)) and not _row_processes(out)
  gallery = (out / "index.html").read_text(encoding="utf-8")
  assert gallery.count("<article class='card ") == 10 and "good/plane_text_paper.png" in gallery
  assert "10 rows: 1 passed, 2 failed, 7 errors;" in capsys.readouterr().out
  if browser.CHROMIUM:  # the class's real gallery, as an instructor opens it
    with browser.open_page(str(out / "index.html"), height_px=2400) as page:
      assert page.evaluate("document.querySelectorAll('.card').length") == 10
      assert page.evaluate("Array.from(document.images, i => i.naturalWidth > 0)") == [True] * 3
      page.screenshot(tmp_path / "gallery.png")
      assert page.console_errors == []
    assert iio2.imread(tmp_path / "gallery.png")[..., :3].std() > 20


def test_a_class_with_accented_names_grades_every_row(tmp_path):
  # The rows a new user saw fail with "no glyph for 'ë'": Zoë, and the brief's own pinyin.
  out = tmp_path / "graded"
  roster = _roster(tmp_path, ["zoe,plane_text,Zoë,,,", "li,plane_name,,李昂,Lǐ Áng,1"],
                   header="id,task,text,name,pinyin,student_id")
  assert cli.main(["batch", roster, "--out", str(out), "--jobs", "2", "--no-video",
                   "--quiet"]) == 0
  summary = _summary(out)
  assert {key: row["status"] for key, row in summary.items()} == {
      "zoe:Zoë": "passed", "li:李昂": "passed"}
  for row in summary.values():  # measured from the simulated tip
    assert float(row["pen_down_line_error_rms_mm"]) < 0.3


def _start_batch(roster, out, *flags):
  return subprocess.Popen([sys.executable, "-m", "robowriter_dmc.cli", "batch", roster,
                           "--out", str(out), "--quiet", "--no-video", *flags],
                          stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                          start_new_session=True)


def _wait_for(predicate, timeout_s=240):
  deadline = time.monotonic() + timeout_s
  while not predicate():
    assert time.monotonic() < deadline, "timed out"
    time.sleep(0.2)


def test_a_killed_batch_resumes_keeping_finished_rows_and_redoing_changed_ones(tmp_path):
  out = tmp_path / "graded"
  lines = ["a,plane_text,Hi,", "b,plane_text,Ho,", "c,plane_text,Ha,"]
  roster = _roster(tmp_path, lines)
  process = _start_batch(roster, out)
  _wait_for(lambda: (out / "a" / "row.json").exists())
  os.killpg(process.pid, signal.SIGKILL)  # the batch and the row under way
  process.wait()
  for name in os.listdir(out):  # a folder named after an id is whole
    if not name.startswith(".") and (out / name).is_dir():
      assert set(os.listdir(out / name)) == _BUNDLE
  done_a = (out / "a" / "row.json").stat().st_mtime_ns
  assert cli.main(["batch", roster, "--out", str(out), "--quiet", "--no-video"]) == 0
  assert (out / "a" / "row.json").stat().st_mtime_ns == done_a  # kept, not redone
  assert {k: r["status"] for k, r in _summary(out).items()} == {
      "a:Hi": "passed", "b:Ho": "passed", "c:Ha": "passed"}
  assert not [n for n in os.listdir(out) if n.startswith(".")]
  done_b = (out / "b" / "row.json").stat().st_mtime_ns
  # A changed row is redone, the others kept.
  _roster(tmp_path, lines[:2] + ["c,plane_text,He,"])
  assert cli.main(["batch", roster, "--out", str(out), "--quiet", "--no-video"]) == 0
  assert (out / "b" / "row.json").stat().st_mtime_ns == done_b
  assert json.loads((out / "c" / "row.json").read_text())["text"] == "He"


def test_a_stopped_batch_stops_its_rows_and_leaves_whole_files_only(tmp_path):
  out = tmp_path / "graded"
  process = _start_batch(_roster(tmp_path, ["a,plane_text,Hi,"]), out)
  _wait_for(lambda: _row_processes(out))
  process.send_signal(signal.SIGTERM)
  assert process.wait(timeout=60) == 128 + signal.SIGTERM
  _wait_for(lambda: not _row_processes(out), timeout_s=10)
  assert not [n for n in os.listdir(out) if n.startswith(".partial")]
  assert sorted(os.listdir(out)) == ["index.html", "summary.csv"]


@pytest.mark.parametrize("flags, message", [
    (["--jobs", "0"], "jobs must be a whole number >= 1"),
    (["--row-timeout", "-1"], "row timeout must be positive"),
])
def test_bad_batch_flags_are_refused(tmp_path, capsys, flags, message):
  roster = _roster(tmp_path, ["a,plane_text,Hi,"])
  assert cli.main(["batch", roster, "--out", str(tmp_path / "o"), *flags]) == 2
  assert message in capsys.readouterr().err
  assert not (tmp_path / "o").exists()


def test_a_roster_that_cannot_be_read_is_refused(tmp_path, capsys):
  assert cli.main(["batch", str(tmp_path / "none.csv"), "--out", str(tmp_path / "o")]) == 2
  assert "no roster file" in capsys.readouterr().err


def test_rows_run_on_a_dask_cluster_give_the_same_bundles(tmp_path):
  distributed = pytest.importorskip("distributed")
  out = tmp_path / "graded"
  roster = _roster(tmp_path, ["good,plane_text,Hi,", "snowman,plane_text,\u2603,"])
  with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False,
                                dashboard_address=None) as cluster:
    assert cli.main(["batch", roster, "--out", str(out), "--quiet",
                     "--dask", cluster.scheduler_address]) == 1
  summary = _summary(out)
  assert summary["good:Hi"]["status"] == "passed"
  assert "no glyph" in summary["snowman:\u2603"]["error"]
  assert set(os.listdir(out / "good")) == _BUNDLE | {"plane_text.mp4"}
  frames = iio2.get_reader(out / "good" / "plane_text.mp4").count_frames()
  report = json.loads((out / "good" / "plane_text_report.json").read_text())
  stride = round(1 / (30 * 0.002))  # control steps a frame at 30 fps
  # Within a frame (and the division's rounding: 6.222 s / 34 ms is 183.0000000000136).
  assert abs(frames - report["simulated_time_s"] / (stride * 0.002)) <= 1 + 1e-9
  assert "good/plane_text.mp4" in (out / "index.html").read_text(encoding="utf-8")


def test_an_unreachable_dask_scheduler_is_a_clear_error(tmp_path, capsys):
  pytest.importorskip("distributed")
  roster = _roster(tmp_path, ["a,plane_text,Hi,"])
  assert cli.main(["batch", roster, "--out", str(tmp_path / "o"), "--quiet",
                   "--dask", "tcp://127.0.0.1:9"]) == 2
  assert "cannot reach the Dask scheduler" in capsys.readouterr().err
