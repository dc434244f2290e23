"""seisframe: seismic parametric studies of planar frames built from the ANCF beam element."""
from ._errors import SeisframeError

__version__ = "0.1.0"

__all__ = ["SeisframeError", "__version__"]
