"""Atomic file writing: temporary file in the target folder, fsync, ``os.replace``."""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path

__all__ = ["atomic_path", "atomic_write_bytes"]


def _fail(exc: OSError, target: Path) -> OSError:
    folder = target.parent
    if not folder.exists():
        why = f"folder {str(folder)!r} does not exist"
    elif not folder.is_dir():
        why = f"{str(folder)!r} is not a folder"
    else:
        why = f"folder {str(folder)!r} is not writable ({exc.strerror or exc})"
    err = type(exc)(exc.errno, f"cannot write {str(target)!r}: {why}")
    err.filename = str(target)
    return err


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a temporary path next to ``path``; on success it replaces ``path``.

    The temporary file is created in the target folder (same file system) with
    the target's suffix, so that writers choosing the format by extension
    work.  After the body returns, the file is fsynced, given the usual
    permissions (``0o666 & ~umask``) and renamed over ``path`` with
    ``os.replace``; the folder is then fsynced.  If anything raises, the
    temporary file is removed and an existing ``path`` is left untouched.

    Raises
    ------
    OSError
        The folder does not exist or is not writable; the message names the
        path.
    """
    target = Path(os.fspath(path))
    folder = target.parent if str(target.parent) else Path(".")
    try:
        fd, tmp_name = tempfile.mkstemp(
            prefix=f".{target.name}.tmp-", suffix=target.suffix, dir=folder
        )
    except OSError as exc:
        raise _fail(exc, target) from exc
    os.close(fd)
    tmp = Path(tmp_name)
    try:
        yield tmp
        with open(tmp, "rb") as fh:
            os.fsync(fh.fileno())
        mask = os.umask(0)
        os.umask(mask)
        os.chmod(tmp, 0o666 & ~mask)
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(OSError):
            tmp.unlink()
        raise
    with contextlib.suppress(OSError):  # directory fsync: best effort (not on all systems)
        dfd = os.open(folder, os.O_RDONLY)
        try:
            os.fsync(dfd)
        finally:
            os.close(dfd)


def atomic_write_bytes(path: str | os.PathLike[str], data: bytes) -> Path:
    """Write ``data`` to ``path`` so that it is either complete or absent.

    See :func:`atomic_path`: the file gets the permissions of a file the user
    creates (``0o666 & ~umask``), and a failure leaves an existing file as it was.

    Returns
    -------
    Path
        ``path``.
    """
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)
    return Path(os.fspath(path))
