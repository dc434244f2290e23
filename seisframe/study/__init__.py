"""The speed/accuracy trade of a campaign's scene: `seisframe study`.

Every setting of the ``[study]`` grid (formulation × integrator × mesh refinement × step) runs the
campaign's scene, is timed on one thread with its kernels compiled, and is compared with one
converged reference (ancf, Newmark, the finest step / 8, twice the finest mesh).
"""
from ._departure import BISECTIONS, LADDER, Departure, departure_measure, find_departures
from ._grid import DT_FACTORS, Setting, expand_settings, study_steps
from ._budget import Cost, predicted_seconds, probe
from ._measure import (COLUMNS, PEAK_FLOOR, QUANTITIES, REFERENCE_DIVISOR, REPEATS, SKIPPED, Measurement, Reference,
                       Response, Study, compare, history_errors, measure, peak_difference, reference_solution,
                       run_study, simulate)
from ._plot import pareto_front, plot_pareto
from ._scene import Scene, State, prepare_scene
from ._table import DEPARTURE_VARIABLES, VARIABLES, default_folder, departure_table, study_dataset, write_study

__all__ = [
    "DT_FACTORS", "Setting", "expand_settings", "study_steps",
    "Cost", "predicted_seconds", "probe",
    "COLUMNS", "PEAK_FLOOR", "QUANTITIES", "REFERENCE_DIVISOR", "REPEATS", "SKIPPED", "Measurement", "Reference",
    "Response", "Study", "compare", "history_errors", "measure", "peak_difference", "reference_solution",
    "run_study", "simulate",
    "pareto_front", "plot_pareto",
    "Scene", "State", "prepare_scene",
    "DEPARTURE_VARIABLES", "VARIABLES", "default_folder", "departure_table", "study_dataset", "write_study",
    "BISECTIONS", "LADDER", "Departure", "departure_measure", "find_departures",
]
