"""A 500-character text, wrapped, through plane_text with the default time limit: time and memory.

    MUJOCO_GL=egl .venv/bin/python bench/long_text.py

Runs the episode three times on one environment (the fast runner) and
reports each run's simulated and wall time, the process's peak resident
memory, and what Python holds after each episode (tracemalloc): the record
grows with the episode's length and nothing else, so the second and third
episodes hold what the first did.
"""

import os
import resource
import time
import tracemalloc

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
if hasattr(os, "sched_setaffinity"):
  os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})

# pylint: disable=g-import-not-at-top,wrong-import-position
import robowriter_dmc
from robowriter_dmc import report
from robowriter_dmc import runner

_WORDS = ("the quick brown fox jumps over the lazy dog while a robot arm writes every letter "
          "of it with a pen on paper and on a sphere ").split()


def text_of(length):
  """Words, wrapped by the task, `length` characters long."""
  words, text = iter(_WORDS * 100), ""
  while len(text) < length:
    text = (text + " " + next(words)).strip()
  return text[:length].rstrip() + "." if len(text) > length else text


def main():
  text = text_of(500)
  tracemalloc.start()
  started = time.perf_counter()
  env = robowriter_dmc.load("plane_text", task_kwargs={"text": text, "wrap": True})
  print(f"{len(text)} characters, {len(env.task.layout.strokes)} strokes; built and planned in "
        f"{time.perf_counter() - started:.1f} s; plan {env.task.plan.duration_s:.0f} s, "
        f"time limit {env._time_limit:.0f} s")  # pylint: disable=protected-access
  for episode in range(3):
    run = runner.run_episode(env)
    figures = report.evaluate(env.task, wall_time_s=run.wall_s)
    held_mb = tracemalloc.get_traced_memory()[0] / 2**20
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"episode {episode + 1}: {run.steps} steps, simulated {run.simulated_s:.1f} s in "
          f"{run.wall_s:.1f} s wall ({run.real_time_factor:.1f}x), ended "
          f"{'back at the start' if run.terminated and not run.fault else run.fault or 'at the limit'}"
          f"; ink {figures['ink_polylines']}/{figures['planned_strokes']} strokes; Python holds "
          f"{held_mb:.0f} MB; peak resident {peak_mb:.0f} MB")


if __name__ == "__main__":
  main()
