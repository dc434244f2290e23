"""The speed/accuracy trade of a campaign's scene: `seisframe study`.

Every setting of the ``[study]`` grid (formulation × integrator × mesh refinement × step) runs the
campaign's scene, is timed on one thread with its kernels compiled, and is compared with one
converged reference (ancf, Newmark, the finest step / 8, twice the finest mesh). A yielding scene
(plastic hinges, ``[analysis] collapse`` or ``[scale] ida``) varies the step and the formulation on
the campaign's mesh, is measured in peak storey drift, peak hinge rotation and collapse intensity
too, against ancf Newmark at the finest step / 8 on the same mesh, whose convergence in the step is
checked Richardson-style (`seisframe.study._yielding`).
"""
from ._departure import BISECTIONS, LADDER, Departure, departure_measure, find_departures
from ._grid import DT_FACTORS, YIELDING_DT_FACTORS, Setting, expand_settings, study_refinements, study_steps
from ._budget import Cost, predicted_seconds, probe
from ._measure import (COLUMNS, CONVERGENCE_COLUMNS, PEAK_FLOOR, QUANTITIES, REFERENCE_DIVISOR, REPEATS, SKIPPED,
                       YIELDING_COLUMNS, Measurement, Reference, Response, Study, compare, history_errors, measure,
                       peak_difference, reference_solution, run_study, simulate, yielding_reference)
from ._plot import pareto_front, plot_pareto
from ._scene import Scene, State, is_yielding, prepare_scene
from ._table import (DEPARTURE_VARIABLES, LADDER_VARIABLES, VARIABLES, default_folder, departure_table, study_dataset,
                     write_study)
from ._yielding import (LADDER_CAP, LADDER_RUNGS, LADDER_SPLITS, LADDER_START, NOMINAL_ORDER, REFERENCE_TOLERANCE,
                        SCENE_SHARE, Climb, Convergence, Ladder, climb, collapse_capacity, hunt_ladder, richardson)

__all__ = [
    "DT_FACTORS", "YIELDING_DT_FACTORS", "Setting", "expand_settings", "study_refinements", "study_steps",
    "Cost", "predicted_seconds", "probe",
    "COLUMNS", "CONVERGENCE_COLUMNS", "PEAK_FLOOR", "QUANTITIES", "REFERENCE_DIVISOR", "REPEATS", "SKIPPED",
    "YIELDING_COLUMNS", "Measurement", "Reference", "Response", "Study", "compare", "history_errors", "measure",
    "peak_difference", "reference_solution", "run_study", "simulate", "yielding_reference",
    "pareto_front", "plot_pareto",
    "Scene", "State", "is_yielding", "prepare_scene",
    "DEPARTURE_VARIABLES", "LADDER_VARIABLES", "VARIABLES", "default_folder", "departure_table", "study_dataset",
    "write_study",
    "LADDER_CAP", "LADDER_RUNGS", "LADDER_SPLITS", "LADDER_START", "NOMINAL_ORDER", "REFERENCE_TOLERANCE",
    "SCENE_SHARE",
    "Climb", "Convergence", "Ladder", "climb", "collapse_capacity", "hunt_ladder", "richardson",
    "BISECTIONS", "LADDER", "Departure", "departure_measure", "find_departures",
]
