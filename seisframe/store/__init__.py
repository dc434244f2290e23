"""The result dataset (xarray, netCDF4 on disk), the typed results it is built from, and the finished
runs that make a campaign resumable."""
from ._checkpoint import Finished, RunStore, checkpoint_folder, read_finished
from ._dataset import build_dataset, dynamic_dataset, open_result, provenance, write_dataset, write_dynamic
from ._summary import Summary, summarize
from ._types import DynamicResult, FrameInfo, MeshLayout, ModalResult, RecordInfo, StaticResult

__all__ = [
    "build_dataset", "dynamic_dataset", "write_dataset", "write_dynamic", "open_result", "provenance",
    "Summary", "summarize", "RunStore", "Finished", "checkpoint_folder", "read_finished",
    "DynamicResult", "FrameInfo", "MeshLayout", "ModalResult", "RecordInfo", "StaticResult",
]
