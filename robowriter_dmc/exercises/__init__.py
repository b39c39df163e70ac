"""Exercises that grade themselves: checkers for the functions students write in the notebooks.

Each `check_*` calls the student's function on many inputs, compares what it
returns with the package's own answer, and gives a `Verdict`: passed or not,
and in plain words what is wrong ("at tau = 0.5 your u is 0.42, expected
0.5"). A function that still raises NotImplementedError is "not implemented
yet", not a traceback. Pure numpy (and vpype, for the stroke order): no MuJoCo
needed.

    from robowriter_dmc import exercises
    exercises.check_minjerk(my_u)
"""

from robowriter_dmc.exercises.checking import Verdict
from robowriter_dmc.exercises.cylinder import check_chord_sag
from robowriter_dmc.exercises.cylinder import check_cylinder_projection
from robowriter_dmc.exercises.dls import check_dls_step
from robowriter_dmc.exercises.dls import check_manipulability
from robowriter_dmc.exercises.force import check_admittance_step
from robowriter_dmc.exercises.glyphs import check_grid_letter
from robowriter_dmc.exercises.hop import check_pen_hop
from robowriter_dmc.exercises.minjerk import check_minjerk
from robowriter_dmc.exercises.minjerk import check_minjerk_duration
from robowriter_dmc.exercises.order import check_greedy_order
from robowriter_dmc.exercises.projection import check_sphere_projection

__all__ = ["Verdict", "check_admittance_step", "check_chord_sag", "check_cylinder_projection",
           "check_dls_step", "check_grid_letter", "check_greedy_order", "check_manipulability",
           "check_minjerk", "check_minjerk_duration", "check_pen_hop", "check_sphere_projection"]
