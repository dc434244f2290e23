"""The result dataset (xarray, netCDF4 on disk) and the checkpoint that makes a campaign resumable."""
from ._checkpoint import Checkpoint, checkpoint_folder
from ._dataset import build_dataset, open_result, write_dataset

__all__ = ["build_dataset", "write_dataset", "open_result", "Checkpoint", "checkpoint_folder"]
