"""Grading a run: the brief's requirements as checks, and the files an instructor grades from.

`checks.check_episode(task)` measures each requirement from the simulated
tip; `trajectory.save(task, path)` writes the per-step arrays;
`joints.plot(task, path)` draws the joint curves against their limits.
"""
