"""Writing a file whole or not at all: a temporary file beside the target, renamed over it."""
import os
import tempfile
from pathlib import Path

from ._errors import SeisframeError

__all__ = ["write_atomically", "commit_file"]


def _umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_atomically(path, write, what="file"):
    """Call ``write(temporary_path)``, then rename the temporary file over `path`.

    A failure leaves `path` as it was (a good result is never replaced by a half-written one).

    Parameters
    ----------
    path : str or Path
        The target; its folder is made if missing.
    write : callable
        Writes the content to the path it is given.
    what : str
        What is written, for the error message.

    Raises
    ------
    SeisframeError
        When the folder or the temporary file cannot be made.
    """
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        handle, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".tmp", dir=path.parent)
        os.close(handle)
    except OSError as error:
        raise SeisframeError(f"{path}: cannot write the {what} ({error.strerror})") from None
    try:
        write(tmp)
        commit_file(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    return path


def commit_file(temporary, path):
    """Rename a finished temporary file over `path` (same file system), with the usual permissions."""
    os.chmod(temporary, 0o666 & ~_umask())  # mkstemp makes it private; a result is an ordinary file
    os.replace(temporary, path)
    return Path(path)
