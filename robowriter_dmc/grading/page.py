"""The run on one page: video, paper, joint curves and the checks, as one HTML file.

The page links its sibling files by name (the bundle's folder travels
whole) and needs nothing else: no scripts, no fonts, no network.
"""

import html
import os

from robowriter_dmc.grading import report as report_lib
from robowriter_dmc.rendering import files as files_lib

_STYLE = """
body { font: 15px/1.45 system-ui, sans-serif; margin: 2em auto; max-width: 1100px; color: #222; }
h1 { font-size: 1.5em; margin-bottom: 0.2em; } .verdict { font-weight: bold; }
.pass { color: #17692b; } .fail { color: #a11d1d; }
table { border-collapse: collapse; margin: 1em 0; }
td, th { padding: 0.3em 0.8em; text-align: left; }
tr:nth-child(even) { background: #f4f4f4; } th { border-bottom: 1px solid #999; }
img, video { max-width: 100%; border: 1px solid #ddd; } figure { margin: 0; }
.pictures { display: grid; grid-template-columns: 1fr 1fr; gap: 1em; }
pre { background: #f6f0f0; padding: 0.6em; overflow-x: auto; } .provenance { color: #666; }
"""


def _number(value):
  if isinstance(value, bool) or value is None:
    return "" if value is None else ("yes" if value else "no")
  if isinstance(value, float):
    return f"{value:.4g}"
  return html.escape(str(value))


def render(task_name, report, files):
  """The page's HTML.

  Args:
    task_name: the task's name, for the title.
    report: the run's `bundle.Report`.
    files: sibling file names by role: "video", "picture", "paper", "joints",
      "report", "trajectory"; a role may be missing.
  """
  passed, grade, figures = report.passed, report.grade, report.figures
  verdict = ("<span class='pass'>PASSED</span>" if passed else "<span class='fail'>FAILED</span>")
  verdict += f" · {_number(grade.score)} / {_number(grade.max_score)} points"
  rows = []
  for check in grade.checks:
    mark = "pass" if check.passed else "fail"
    limit = "" if check.limit is None else f"{_number(check.limit)} {check.unit}"
    rows.append(f"<tr class='{mark}'><td>{html.escape(check.name)}</td>"
                f"<td>{html.escape(check.description)}</td>"
                + ("<td>not measured</td>" if check.measured is None else
                   f"<td>{_number(check.measured)} {html.escape(check.unit)}</td>")
                + f"<td>{html.escape(limit)}</td>"
                + f"<td>{'pass' if check.passed else 'FAIL'}</td></tr>")
  media = []
  if "video" in files:
    media.append(f"<video controls muted src='{html.escape(files['video'])}'></video>")
  for role, caption in (("picture", "the scene at the end"), ("paper", "the paper, from above")):
    if role in files:
      media.append(f"<figure><img src='{html.escape(files[role])}' alt='{caption}'>"
                   f"<figcaption>{caption}</figcaption></figure>")
  joints = (f"<h2>Joint curves</h2><img src='{html.escape(files['joints'])}' "
            "alt='joint angles, speeds and accelerations'>" if "joints" in files else "")
  downloads = " · ".join(f"<a href='{html.escape(files[role])}'>{caption}</a>"
                         for role, caption in (("report", "report"), ("trajectory", "trajectory"),
                                               ("policy_output", "what the policy printed"))
                         if role in files)
  fault = ""
  if figures.fault:  # a policy's fault carries its traceback: the first line, then it
    first, _, rest = figures.fault.partition("\n")
    fault = (f"<p class='fail'>The episode ended early: {html.escape(first)}</p>"
             + (f"<pre>{html.escape(rest)}</pre>" if rest else ""))
  return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<title>{html.escape(task_name)}: {'passed' if passed else 'failed'}</title>
<style>{_STYLE}</style></head>
<body>
<h1>{html.escape(task_name)} <span class="verdict">{verdict}</span></h1>
<p>{_content(figures)} · controller:
{html.escape(str(figures.controller))}{' · policy: ' + html.escape(report.provenance.policy)
 if report.provenance.policy else ''} · simulated {_number(figures.simulated_time_s)} s</p>
{fault}
<div class="pictures">{''.join(media)}</div>
<h2>Checks</h2>
<table><tr><th>check</th><th>what it asks</th><th>measured</th><th>limit</th><th></th></tr>
{''.join(rows)}</table>
{joints}
<p>{downloads}</p>
{_provenance(report.provenance)}
</body></html>
"""


def _content(figures):
  """What was written, in words: the text, a drawing's pen-up travel in both orders, or a hand."""
  if figures.hand_strokes is not None:
    return html.escape(f"A recorded hand: {report_lib.hand_words(figures)}")
  if figures.pen_up_travel_m is None:
    return f"Text: <q>{html.escape(str(figures.text))}</q>"
  return html.escape(f"A drawing: {report_lib.travel_words(figures)}")


def _provenance(record):
  """One line: what graded the run (a `provenance.Provenance`), and how its policy was confined."""
  parts = [f"graded by robowriter_dmc {record.package_version}"
           + (f" at {record.git_commit[:12]}" if record.git_commit else ""),
           f"seed {record.seed}"]
  if record.sandbox:
    parts.append(f"the policy ran in the {record.sandbox} sandbox")
  if record.policy_sha256:
    parts.append(f"its file's SHA-256 {record.policy_sha256[:16]}…")
  return f"<p class='provenance'>{html.escape(' · '.join(parts))}</p>"


def write(path, task_name, report, files):
  """Writes `render(...)` to `path`, whole or not at all; `files` are names beside it."""
  folder = os.path.dirname(os.path.abspath(path))
  present = {role: name for role, name in files.items()
             if os.path.exists(os.path.join(folder, name))}
  with files_lib.atomic_path(path) as temporary:
    with open(temporary, "w", encoding="utf-8") as f:
      f.write(render(task_name, report, present))
