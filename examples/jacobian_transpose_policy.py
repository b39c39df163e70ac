"""A plain baseline against the built-in controller: the Jacobian transpose writes, but worse.

    MUJOCO_GL=egl .venv/bin/python examples/jacobian_transpose_policy.py [TASK]

Runs the task's default content under `policies.builtin` and under
`policies.jacobian_transpose` (both in the external mode) and prints a
Markdown table of what each wrote, measured from the simulated tip.
"""

import sys

import robowriter_dmc
from robowriter_dmc import policies
from robowriter_dmc import report
from robowriter_dmc import runner

_COLUMNS = (("pen_down_line_error_rms_mm", "line RMS mm", "{:.3f}"),
            ("pen_down_line_error_max_mm", "line max mm", "{:.2f}"),
            ("pen_down_surface_error_max_mm", "surface max mm", "{:.2f}"),
            ("ink_polylines", "inked runs", "{}"), ("planned_strokes", "strokes", "{}"),
            ("joint_speed_max_radps", "joint max rad/s", "{:.2f}"),
            ("simulated_time_s", "episode s", "{:.1f}"))


def main():
  task_name = sys.argv[1] if len(sys.argv) > 1 else "plane_text"
  print("| policy | " + " | ".join(c[1] for c in _COLUMNS) + " |")
  print("|---" * (len(_COLUMNS) + 1) + "|")
  for name in ("builtin", "jacobian_transpose"):
    env = robowriter_dmc.load(task_name, task_kwargs={"controller": "external"})
    run = runner.run_episode(env, getattr(policies, name)(env))
    figures = report.evaluate(env.task, wall_time_s=run.wall_s)
    cells = " | ".join(form.format(figures[key]) for key, _, form in _COLUMNS)
    print(f"| {name} | {cells} |" + (f" fault: {run.fault}" if run.fault else ""))


if __name__ == "__main__":
  main()
