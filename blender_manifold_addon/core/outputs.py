"""Output files written all or nothing.

Every path is checked before anything is written: its folder must exist and
the path must be a regular file or nothing (a symlink is followed to its
target, which is replaced and the link kept); a FIFO, a device, a folder or
a read-only file is refused. Each file is then written into a private
temporary folder beside its target, and only when all are complete and on
disk are they renamed into place, so a failure (or an interrupt) anywhere
leaves every earlier file as it was and no temporary behind."""

import os
import shutil
import stat
import tempfile
from typing import Callable


class OutputPathError(OSError):
    """An output path that cannot take a file; names the path and why."""


_KINDS = [(stat.S_ISDIR, "a folder"), (stat.S_ISFIFO, "a FIFO"), (stat.S_ISCHR, "a device"),
          (stat.S_ISBLK, "a device"), (stat.S_ISSOCK, "a socket")]


def target(path: str | os.PathLike) -> str:
    """The regular file ``path`` names (through symlinks); raises
    ``OutputPathError`` when it cannot be replaced by a new file."""
    path = os.fspath(path)
    real = os.path.realpath(path)
    directory = os.path.dirname(real)
    if not os.path.isdir(directory):
        raise OutputPathError(f"cannot write {path}: directory {directory} does not exist")
    try:
        mode = os.stat(real).st_mode
    except FileNotFoundError:
        if not os.access(directory, os.W_OK):
            raise OutputPathError(f"cannot write {path}: directory {directory} is not "
                                  f"writable") from None
        return real
    for test, kind in _KINDS:
        if test(mode):
            raise OutputPathError(f"cannot write {path}: it is {kind}, not a regular file")
    if not mode & (stat.S_IWUSR | stat.S_IWGRP | stat.S_IWOTH):
        raise OutputPathError(f"cannot write {path}: the file is read-only")
    return real


class Outputs:
    """Files to write together: ``add`` each (its path is checked at once),
    then ``commit``; as a context manager, commits on success and discards
    the temporary files on any exception."""

    def __init__(self):
        self.staged = []  # (temporary folder, file in it, target)

    def add(self, path: str | os.PathLike, write: Callable[[str], None]) -> None:
        """Check ``path`` and call ``write(temporary path)``, which must create
        that file (the temporary path has the target's name, in a new folder)."""
        real = target(path)
        if any(real == t for _, _, t in self.staged):
            raise OutputPathError(f"cannot write {os.fspath(path)}: another output names "
                                  f"the same file")
        folder = tempfile.mkdtemp(prefix=f".{os.path.basename(real)}.", suffix=".tmp",
                                  dir=os.path.dirname(real))
        tmp = os.path.join(folder, os.path.basename(real))
        self.staged.append((folder, tmp, real))
        write(tmp)

    def commit(self) -> None:
        """Rename every file into place."""
        for _, tmp, real in self.staged:
            # the new file gets the mode of the one it replaces, or rw-r--r--
            try:
                mode = stat.S_IMODE(os.stat(real).st_mode)
            except FileNotFoundError:
                mode = 0o644
            os.chmod(tmp, mode)
        for _, tmp, real in self.staged:
            os.replace(tmp, real)
        self.discard()

    def discard(self) -> None:
        for folder, _, _ in self.staged:
            shutil.rmtree(folder, ignore_errors=True)
        self.staged = []

    def __enter__(self):
        return self

    def __exit__(self, kind, error, trace):
        if kind is None:
            self.commit()
        else:
            self.discard()


def file_writer(write_fn: Callable) -> Callable[[str], None]:
    """A ``write(path)`` for ``Outputs.add`` from ``write_fn(binary file)``:
    the file is flushed to disk before it counts as complete."""
    def write(path):
        with open(path, "wb") as f:
            write_fn(f)
            f.flush()
            os.fsync(f.fileno())
    return write


def atomic_write(path: str | os.PathLike, write_fn: Callable) -> None:
    """Write one file through ``write_fn(binary file)``, all or nothing."""
    with Outputs() as out:
        out.add(path, file_writer(write_fn))


