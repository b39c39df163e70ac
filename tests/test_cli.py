"""The command line, on real files in a temporary folder."""

import html.parser
import io
import json
import tarfile

import imageio.v3 as iio
import imageio_ffmpeg
import numpy as np

from robowriter_dmc import cli
from robowriter_dmc.grading import bundle
from robowriter_dmc.grading import checks
from robowriter_dmc.planning.glyphs import hanzi
from tests import svgs

# A report's figures without contact, in its order.
_FIGURES = ("text", "controller", "fault", "simulated_time_s", "plan_duration_s", "steps",
            "pen_down_surface_error_rms_mm", "pen_down_surface_error_max_mm", "surface_offset",
            "pen_down_above_surface_max_mm", "pen_down_below_surface_max_mm", "ink_coverage",
            "ink_on_sheet_error_max_mm", "pen_down_line_error_rms_mm",
            "pen_down_line_error_max_mm", "joint_speed_max_radps",
            "pen_down_joint_speed_max_radps", "pen_down_joint_accel_max_radps2", "ink_polylines",
            "planned_strokes", "ink_length_m", "planned_length_m", "ink_inside_area",
            "ink_min_base_distance_m", "end_pose_error_rad")


def test_run_writes_the_picture_the_paper_and_the_report(tmp_path, capsys):
  code = cli.main(["run", "plane_text", "--text", "Hi", "--out", str(tmp_path), "--quiet",
                   "--image-size", "320x240"])
  assert code == 0
  picture = iio.imread(tmp_path / "plane_text.png")
  assert picture.shape == (240, 320, 3) and picture.std() > 5  # not a blank frame
  assert iio.imread(tmp_path / "plane_text_overview.png").shape == (240, 320, 3)
  assert iio.imread(tmp_path / "plane_text_paper.png").ndim == 3
  figures = json.loads((tmp_path / "plane_text_report.json").read_text())
  assert figures["task"] == "plane_text" and figures["text"] == "Hi"
  assert figures["ink_polylines"] == figures["planned_strokes"] == 5
  assert figures["pen_down_surface_error_max_mm"] < 1.0
  assert figures["wall_time_s"] > 0
  assert figures["passed"] and all(c["passed"] for c in figures["checks"])
  # The report's entries, in its order: what graded/summary.csv and a course's scripts read.
  assert list(figures) == [
      "task", "task_kwargs", "policy", *_FIGURES, "wall_time_s", "real_time_factor",
      "terminated", "passed", "score", "max_score", "checks", "provenance"]
  assert [c["name"] for c in figures["checks"]] == [
      r.name for r in checks.REQUIREMENTS if r.applies("plane_text", None)]
  assert all(list(c) == ["name", "description", "measured", "limit", "unit", "passed", "score",
                         "max_score"] for c in figures["checks"])
  written = (tmp_path / "plane_text_report.json").read_text(encoding="utf-8")
  read_back = bundle.Report.from_json(figures)
  assert json.dumps(read_back.to_json(), indent=2, ensure_ascii=False) + "\n" == written
  assert read_back.figures.end_pose_error_rad == figures["checks"][1]["measured"]
  trajectory = np.load(tmp_path / "plane_text_trajectory.npz")
  assert set(trajectory.files) == {"t", "q", "dq", "tip", "target", "pen_down"}
  assert trajectory["q"].shape == (len(trajectory["t"]), 6) and trajectory["pen_down"].any()
  np.testing.assert_allclose(np.diff(trajectory["t"]), 0.002, atol=1e-9)
  assert iio.imread(tmp_path / "plane_text_joints.png").std() > 5
  assert not list(tmp_path.glob(".partial-*"))
  assert "plane_text.png" in capsys.readouterr().out


def test_bad_input_is_a_message_and_no_files(tmp_path, capsys):
  assert cli.main(["run", "plane_text", "--text", "☃", "--out", str(tmp_path)]) == 2
  assert "'☃'" in capsys.readouterr().err
  assert cli.main(["run", "plane_poem", "--out", str(tmp_path)]) == 2
  assert "plane_name" in capsys.readouterr().err
  assert cli.main(["run", "plane_text", "--cameras", "selfie", "--out", str(tmp_path)]) == 2
  assert "top_down" in capsys.readouterr().err
  assert not list(tmp_path.iterdir())


def test_tasks_lists_the_six_tasks(capsys):
  assert cli.main(["tasks"]) == 0
  out = capsys.readouterr().out
  assert all(name in out for name in ("plane_name", "plane_text", "plane_drawing", "sphere_name",
                                      "sphere_text", "sphere_drawing"))
  assert cli.main(["tasks", "sphere_drawing"]) == 0
  out = capsys.readouterr().out
  assert "svg (a string" in out and "width (in [0.005, 1] m)" in out and "font (" not in out


def test_run_draws_an_svg_file_and_reports_its_travel(tmp_path, capsys):
  drawing = tmp_path / "tiny.svg"
  drawing.write_text(svgs.TINY, encoding="utf-8")
  out = tmp_path / "out"
  code = cli.main(["run", "sphere_drawing", "--svg", str(drawing), "--height", "0.02", "--out",
                   str(out), "--quiet", "--image-size", "640x480", "--cameras", "top_down"])
  assert code == 0
  printed = capsys.readouterr().out
  assert "pen-up travel" in printed and "in the file's order" in printed
  red, green, blue = np.moveaxis(iio.imread(out / "sphere_drawing.png").astype(int), -1, 0)
  assert ((blue > red + 40) & (blue > green + 40)).sum() > 80  # the ink shows
  figures = json.loads((out / "sphere_drawing_report.json").read_text())
  assert figures["text"] == "" and figures["passed"]
  assert figures["task_kwargs"] == {"svg": str(drawing), "height": 0.02}
  assert list(figures)[list(figures).index("real_time_factor") + 1:][:5] == [
      "pen_up_travel_m", "pen_up_travel_s", "file_order_pen_up_travel_m",
      "file_order_pen_up_travel_s", "file_order_plan_duration_s"]
  assert "A drawing: pen-up travel" in (out / "sphere_drawing.html").read_text(encoding="utf-8")


def test_video_has_a_frame_every_step_of_playback(tmp_path):
  code = cli.main(["run", "plane_text", "--text", "Hi", "--out", str(tmp_path), "--quiet",
                   "--image-size", "160x128", "--video", "--fps", "10", "--speed", "2",
                   "--cameras", "top_down"])
  assert code == 0
  frames, seconds = imageio_ffmpeg.count_frames_and_secs(str(tmp_path / "plane_text.mp4"))
  simulated = json.loads((tmp_path / "plane_text_report.json").read_text())["simulated_time_s"]
  # One frame at the start, then one per 2 / 10 s of simulated time.
  assert frames == 1 + int(simulated / 0.2)
  assert not list(tmp_path.glob(".partial-*"))


def test_run_grades_a_students_policy_from_a_file(tmp_path, capsys):
  student = tmp_path / "my_controller.py"
  student.write_text("from robowriter_dmc.control import policies\n\n"
                     "def make_policy(env):\n  return policies.jacobian_transpose(env)\n")
  out = tmp_path / "out"
  code = cli.main(["run", "plane_text", "--text", "Hi", "--out", str(out), "--quiet",
                   "--image-size", "160x120", "--cameras", "top_down",
                   "--policy", f"{student}:make_policy"])
  err = capsys.readouterr().err
  figures = json.loads((out / "plane_text_report.json").read_text())
  assert figures["controller"] == "external" and figures["policy"].endswith(":make_policy")
  assert figures["task_kwargs"]["controller"] == "external" and figures["fault"] is None
  assert figures["ink_polylines"] >= figures["planned_strokes"] == 5
  assert 0.2 < figures["pen_down_line_error_rms_mm"] < 3.0  # the baseline's, not the built-in's
  # It writes, but not within the brief's tracking: graded like any run, and failed.
  failed = {c["name"] for c in figures["checks"] if not c["passed"]}
  assert "tracking_max" in failed and "finished" not in failed and "start_pose" not in failed
  assert code == 1 and not figures["passed"] and "FAILED tracking_max" in err


def test_a_policy_that_does_not_import_is_a_message_and_no_files(tmp_path, capsys):
  broken = tmp_path / "broken.py"
  broken.write_text("import numpy as np\nthis is not python\n")
  out = tmp_path / "out"
  assert cli.main(["run", "plane_text", "--out", str(out), "--policy", f"{broken}:make"]) == 2
  err = capsys.readouterr().err
  assert "the policy did not start: policy_error" in err and "NameError" in err
  assert not out.exists()


def test_a_policy_that_breaks_the_pen_fails_the_run(tmp_path, capsys):
  student = tmp_path / "press.py"
  student.write_text(
      "import numpy as np\n\n"
      "def make(env):\n"
      "  def policy(timestep):\n"
      "    _, jac, _, _ = env.task.kinematics.at(timestep.observation['joint_pos'])\n"
      "    return np.linalg.pinv(jac) @ np.array([0.0, 0.0, -0.3])\n"
      "  return policy\n")
  out = tmp_path / "out"
  code = cli.main(["run", "plane_text", "--text", "Hi", "--out", str(out), "--quiet",
                   "--image-size", "160x120", "--cameras", "top_down", "--policy",
                   f"{student}:make"])
  assert code == 1
  assert "ended early" in capsys.readouterr().err
  figures = json.loads((out / "plane_text_report.json").read_text())
  assert figures["fault"].startswith(("pen_through_surface", "arm_hit_surface"))


class _Links(html.parser.HTMLParser):
  """The files a page refers to, and its table rows."""

  def __init__(self):
    super().__init__()
    self.links, self.rows, self.tags = [], [], set()

  def handle_starttag(self, tag, attrs):
    self.tags.add(tag)
    attrs = dict(attrs)
    self.links += [attrs[k] for k in ("src", "href") if k in attrs]
    if tag == "tr" and "class" in attrs:
      self.rows.append(attrs["class"])


def test_the_page_shows_the_run_and_links_only_files_that_are_there(tmp_path):
  code = cli.main(["run", "plane_text", "--text", "Hi", "--out", str(tmp_path), "--quiet",
                   "--image-size", "160x120", "--video", "--video-size", "160x128", "--fps", "5",
                   "--speed", "4", "--cameras", "top_down"])
  assert code == 0
  page = _Links()
  page.feed((tmp_path / "plane_text.html").read_text(encoding="utf-8"))
  report = json.loads((tmp_path / "plane_text_report.json").read_text())
  assert {"plane_text.mp4", "plane_text.png", "plane_text_paper.png", "plane_text_joints.png",
          "plane_text_report.json", "plane_text_trajectory.npz"} == set(page.links)
  assert all((tmp_path / link).exists() for link in page.links)  # relative, beside it
  assert "video" in page.tags and "script" not in page.tags  # offline: nothing to fetch
  assert page.rows == ["pass" if c["passed"] else "fail" for c in report["checks"]]
  assert iio.imread(tmp_path / "plane_text.mp4", index=0).shape == (128, 160, 3)


def test_a_bad_video_size_is_a_message(tmp_path, capsys):
  assert cli.main(["run", "plane_text", "--video-size", "big", "--out", str(tmp_path)]) == 2
  assert "--video-size" in capsys.readouterr().err and not list(tmp_path.iterdir())


def test_a_radius_change_on_a_plane_is_a_message(tmp_path, capsys):
  args = ["run", "plane_text", "--surface-offset", "0,0,0,0,0.01", "--out", str(tmp_path)]
  assert cli.main(args) == 2
  err = capsys.readouterr().err
  assert "5th number, dr" in err and "4 numbers" in err and not list(tmp_path.iterdir())


def test_fonts_fetch_from_a_tarball_refuses_one_that_is_not_the_pinned_data(tmp_path, capsys,
                                                                            monkeypatch):
  monkeypatch.setenv("ROBOWRITER_DATA_DIR", str(tmp_path / "data"))
  impostor = tmp_path / hanzi.TARBALL_NAME
  with tarfile.open(impostor, "w:gz") as archive:  # the right name, the wrong content
    content = b'{"medians": [[[0, 0], [900, 900]]]}'
    member = tarfile.TarInfo("package/张.json")
    member.size = len(content)
    archive.addfile(member, io.BytesIO(content))
  assert cli.main(["fonts", "fetch", "--from", str(impostor)]) == 1
  error = capsys.readouterr().err
  assert "integrity check failed" in error and "refusing to install it" in error
  assert cli.main(["fonts", "fetch", "--from", str(tmp_path / "nowhere.tgz")]) == 2
  error = capsys.readouterr().err
  assert "does not exist" in error and "npm pack hanzi-writer-data@2.0.1" in error
  assert cli.main(["fonts", "list", "--from", str(impostor)]) == 2
  assert "--from goes with `fonts fetch`" in capsys.readouterr().err
  assert not (tmp_path / "data").exists()


def test_a_bottle_is_pictured_by_its_label_camera_too(tmp_path, capsys):
  code = cli.main(["run", "plane_text", "--surface", "cylinder", "--text", "Hi", "--out",
                   str(tmp_path), "--quiet", "--image-size", "160x120"])
  assert code == 0
  # From above first, then the overview, then the bottle's own camera, one file each (no folder).
  pictures = {p.name: iio.imread(p) for p in tmp_path.glob("plane_text*.png")
              if not p.name.endswith(("_paper.png", "_joints.png"))}
  assert sorted(pictures) == ["plane_text.png", "plane_text_bottle_close_up.png",
                              "plane_text_overview.png"]
  assert all(p.shape == (120, 160, 3) for p in pictures.values())
  assert not np.array_equal(pictures["plane_text.png"], pictures["plane_text_bottle_close_up.png"])
  assert "plane_text_bottle_close_up.png" in capsys.readouterr().out
