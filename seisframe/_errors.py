"""The one exception a user's mistake raises."""

__all__ = ["SeisframeError"]


class SeisframeError(Exception):
    """A mistake in the user's input: a campaign key, a node, a record file.

    The message is one line that names what is wrong (the key, the node or the file); the CLI prints
    it and exits non-zero, never with a traceback.
    """
