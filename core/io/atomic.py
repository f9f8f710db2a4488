"""Outputs that appear whole or not at all.

Every file is written under a temporary name in its destination folder and renamed over
the final name only after it was written completely (``os.replace`` is atomic within one
file system), so a crash or a cancel never leaves a half-written output behind.
"""
import contextlib
import os
import tempfile

from ..errors import OutputError

__all__ = ["atomic_output", "check_output_path"]


def check_output_path(path, inputs=(), overwrite=True):
    """Raise :class:`OutputError` unless *path* can be written without harming an input.

    Parameters
    ----------
    path : str or os.PathLike
        Output file to be written.
    inputs : iterable of path-like
        Input files that must never be overwritten.
    overwrite : bool
        Whether an existing output may be replaced.
    """
    path = os.fspath(path)
    real = os.path.realpath(path)
    for inp in inputs:
        if inp is not None and os.path.exists(inp) and os.path.realpath(os.fspath(inp)) == real:
            raise OutputError(f"Output '{path}' is the input file; choose another output name "
                              f"(inputs are never overwritten).")
    folder = os.path.dirname(real) or "."
    if not os.path.isdir(folder):
        raise OutputError(f"Output folder '{folder}' does not exist; create it or choose another.")
    # the mode bits as well as access(): root may write anywhere, but a folder or file the
    # user made read-only says "do not write here" to root too
    if not os.access(folder, os.W_OK) or not os.stat(folder).st_mode & 0o222:
        raise OutputError(f"Output folder '{folder}' is not writable; choose another or change its permissions.")
    if os.path.isdir(real):
        raise OutputError(f"Output '{path}' is a folder; give a file name.")
    if os.path.exists(real):
        if not os.access(real, os.W_OK) or not os.stat(real).st_mode & 0o222:
            raise OutputError(f"Output '{path}' exists and is read-only; choose another name or make it "
                              f"writable if it may be replaced.")
        if not overwrite:
            raise OutputError(f"Output '{path}' exists; choose another name, delete it, or allow overwriting "
                              f"(--overwrite).")
    return path


@contextlib.contextmanager
def atomic_output(path):
    """Yield a temporary path beside *path*; rename it to *path* when the block succeeds.

    The temporary file keeps *path*'s suffix (laspy chooses LAZ compression from it). On
    any exception, KeyboardInterrupt included, the temporary file is removed and *path*
    is left as it was.
    """
    path = os.fspath(path)
    folder, name = os.path.split(os.path.abspath(path))
    stem, suffix = os.path.splitext(name)
    fd, tmp = tempfile.mkstemp(prefix=f".{stem}.", suffix=f".partial{suffix}", dir=folder)
    os.close(fd)
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600; outputs get the usual mode
    try:
        yield tmp
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.remove(tmp)
        raise
