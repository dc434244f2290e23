"""The result dataset (xarray, netCDF4 on disk)."""
from ._dataset import build_dataset, write_dataset

__all__ = ["build_dataset", "write_dataset"]
