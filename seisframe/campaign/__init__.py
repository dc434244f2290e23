"""Campaigns: the grid of variants, damping, scales and records, run on the local cores."""
from ._inputs import read_inputs, scale_factors, time_grid, unit_ground
from ._run import Variant, damping_table, fingerprint, output_nodes, prepare_variant, run_campaign

__all__ = ["read_inputs", "scale_factors", "time_grid", "unit_ground", "Variant", "damping_table", "output_nodes",
           "prepare_variant", "run_campaign", "fingerprint"]
