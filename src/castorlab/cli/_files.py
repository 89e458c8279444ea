"""Safe outputs at the edge of the command line.

Everything the commands write goes through here, so that every output

- is whole: a file is written to a temporary file beside it and renamed into
  place; a report folder is built in a temporary folder beside the target and
  moved into place when complete, so an interrupted run never leaves a folder
  that mixes two runs;
- touches nothing outside: a symbolic link at the target is never written
  through (it is refused), a read-only file is not replaced, and a folder that
  holds files castorlab did not make is refused unless ``--force``;
- has the user's file mode (``0o666 & ~umask``, folders ``0o777 & ~umask``),
  not the 0600 of temporary files;
- leaves no temporary file behind on an error, Ctrl-C or SIGTERM (the command
  line turns SIGTERM into an exception, :class:`Terminated`, so clean-up runs).

The numeric core and :mod:`castorlab.report` know nothing of this: the report
is drawn into the folder :class:`OutputFolder` hands out.
"""

from __future__ import annotations

import os
import shutil
import signal
import stat
import tempfile
from contextlib import contextmanager
from pathlib import Path

__all__ = ["Terminated", "check_file_target", "atomic_file", "write_bytes", "OutputFolder", "MARKER", "umask"]

#: the list of files castorlab wrote into an output folder (so that a rerun may replace them)
MARKER = ".castorlab-output"


class Terminated(BaseException):
    """SIGTERM arrived; raised like KeyboardInterrupt so that temporary files are cleaned up.

    A :class:`BaseException`, not an :class:`Exception`, so that no ``except Exception``
    swallows it on the way out; :func:`castorlab.cli.main` turns it into exit status 143.

    Parameters
    ----------
    *args : object
        As for :class:`BaseException`; the SIGTERM handler passes none.
    """


def umask() -> int:
    """The process umask (read without changing it for longer than the call).

    Returns
    -------
    int
        The permission bits the umask clears, e.g. ``0o022``.
    """
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def _error(message: str):
    from castorlab.errors import ParameterError

    return ParameterError(message)


def check_file_target(path, option: str) -> Path:
    """``path`` as a Path if it may be written as a new or replaced file, else a ParameterError.

    Refused: an empty name, a folder, a symbolic link (never written through), a
    file that is not writable (read-only files are not replaced), a missing parent folder.
    A terminal, ``/dev/null`` or a named pipe is allowed (written in place).

    Parameters
    ----------
    path : path-like or None
        The file to write.
    option : str
        The option that named it (e.g. ``'--out'``), for the message.

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    if path is None or str(path) == "":
        raise _error(f"{option}: an empty path; give a file name (or omit {option} for standard output)")
    path = Path(path)
    if path.is_symlink():
        raise _error(f"{option} {path}: is a symbolic link; castorlab does not write through links (remove it or "
                     "give another name)")
    if path.is_dir():
        raise _error(f"{option} {path}: is a folder; give a file name")
    if path.exists():
        if _is_special(path):
            return path
        if not path.is_file():
            raise _error(f"{option} {path}: is not a regular file; not replaced")
        if not os.access(path, os.W_OK) or not os.stat(path).st_mode & 0o222:   # root may write anything
            raise _error(f"{option} {path}: the file is read-only; not replaced")
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.is_dir():
        raise _error(f"{option} {path}: the folder {parent} does not exist")
    return path


def _is_special(path: Path) -> bool:
    """A character device (a terminal, /dev/null) or a named pipe: written in place, never replaced."""
    try:
        mode = os.stat(path).st_mode
    except OSError:
        return False
    return stat.S_ISCHR(mode) or stat.S_ISFIFO(mode)


@contextmanager
def _named(path, option: str):
    """An OSError about the temporary file beside ``path`` as an error about ``path``, the file the user named.

    Without it ``--out /proc/x`` said "No such file or directory: /proc/.x.castorlab-1a2b.tmp".
    """
    try:
        yield
    except OSError as error:
        why = (error.strerror or str(error)).rstrip(".")
        raise _error(f"{option} {path}: cannot write there ({why[0].lower() + why[1:] if why else 'refused'})") \
            from None


@contextmanager
def atomic_file(path, option: str, binary: bool = False):
    """A stream to a temporary file beside ``path``, renamed onto ``path`` when the block ends without error.

    The temporary file has the user's file mode (``0o666 & ~umask``) and is removed on
    any error, Ctrl-C or :class:`Terminated`; the target is checked again
    (:func:`check_file_target`) just before the rename.

    Parameters
    ----------
    path : path-like
        The file to write.
    option : str
        The option that named it, for messages.
    binary : bool, optional
        A binary stream instead of a text stream (default False; text is written with
        ``newline=''``).

    Yields
    ------
    io.IOBase
        The stream to write to.
    """
    path = check_file_target(path, option)
    if _is_special(path):   # a terminal, /dev/null or a named pipe: written as it is, never replaced
        with open(path, "wb" if binary else "w", **({} if binary else {"newline": ""})) as stream:
            yield stream
        return
    with _named(path, option):
        handle, temporary = tempfile.mkstemp(dir=path.parent if str(path.parent) else ".",
                                             prefix=f".{path.name}.castorlab-", suffix=".tmp")
    try:
        os.fchmod(handle, 0o666 & ~umask())
        with os.fdopen(handle, "wb" if binary else "w", **({} if binary else {"newline": ""})) as stream:
            yield stream
        check_file_target(path, option)   # nothing planted a link meanwhile
        with _named(path, option):
            os.replace(temporary, path)
    except BaseException:
        try:
            os.unlink(temporary)
        except FileNotFoundError:
            pass
        raise


def write_bytes(path, data: bytes, option: str) -> Path:
    """Write ``data`` to ``path`` atomically (see :func:`atomic_file`).

    Parameters
    ----------
    path : path-like
        The file to write.
    data : bytes
        Its whole content (e.g. a rendered picture).
    option : str
        The option that named it, for messages.

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    with atomic_file(path, option, binary=True) as stream:
        stream.write(data)
    return Path(path)


@contextmanager
def _signals_held():
    """Hold SIGINT and SIGTERM for the few renames that swap a folder into place."""
    holdable = hasattr(signal, "pthread_sigmask")
    if holdable:
        old = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT, signal.SIGTERM})
    try:
        yield
    finally:
        if holdable:
            signal.pthread_sigmask(signal.SIG_SETMASK, old)


class OutputFolder:
    """A folder written whole: ``with OutputFolder(target, '--out') as folder:`` write into ``folder``.

    Parameters
    ----------
    target : path-like
        The folder to create or replace.
    option : str
        The option that named it, for messages.
    force : bool
        Write into a folder that holds files castorlab did not make (they are
        kept; files of the same name are replaced, never written through).
    protect : iterable of path-like
        Files that must never be replaced, even with ``force`` (e.g. a dataset's trial files).

    Without ``force`` the target must not exist, be empty, or hold only what a
    previous run wrote (listed in :data:`MARKER`); it is then replaced as a whole.
    """

    def __init__(self, target, option: str, *, force: bool = False, protect=()):
        if target is None or str(target) == "":
            raise _error(f"{option}: an empty path; give a folder name")
        if Path(target).name in ("", ".", "..") or Path(target).resolve() == Path.cwd().resolve():
            raise _error(f"{option} {target}: give the output folder a name (it is moved into place as a whole, "
                         "so it cannot be the current folder or its parent)")
        self.target, self.option, self.force = Path(target), option, force
        self.protect = {Path(p).resolve() for p in protect}
        self.temporary: Path | None = None
        self._check()
        parent = self.target.parent if str(self.target.parent) else Path(".")
        with _named(self.target, option):   # can a folder be made there? (before the work, not after it)
            os.rmdir(tempfile.mkdtemp(dir=parent, prefix=f".{self.target.name}.castorlab-", suffix=".tmp"))

    def _check(self) -> None:
        target, option = self.target, self.option
        if target.is_symlink():
            raise _error(f"{option} {target}: is a symbolic link; castorlab does not write through links")
        if target.exists() and not target.is_dir():
            raise _error(f"{option} {target}: exists and is not a folder")
        parent = target.parent if str(target.parent) else Path(".")
        if not parent.is_dir():
            raise _error(f"{option} {target}: the folder {parent} does not exist")
        if target.is_dir():
            foreign = self.foreign()
            if foreign and not self.force:
                shown = ", ".join(foreign[:3]) + (f" and {len(foreign) - 3} more" if len(foreign) > 3 else "")
                raise _error(f"{option} {target}: the folder holds files castorlab did not write ({shown}); "
                             "give an empty or new folder, or --force to write beside them")
            if self.force and not os.access(target, os.W_OK):
                raise _error(f"{option} {target}: the folder is read-only")

    def foreign(self) -> list[str]:
        """Entries of the existing target that no castorlab run wrote there.

        Returns
        -------
        list of str
            Their names, sorted (the marker file :data:`MARKER` is not among them).
        """
        ours = set()
        marker = self.target / MARKER
        if marker.is_file() and not marker.is_symlink():
            ours = set(marker.read_text(errors="replace").splitlines())
        return sorted(entry.name for entry in self.target.iterdir() if entry.name != MARKER and entry.name not in ours)

    def __enter__(self) -> Path:
        parent = self.target.parent if str(self.target.parent) else Path(".")
        with _named(self.target, self.option):
            self.temporary = Path(tempfile.mkdtemp(dir=parent, prefix=f".{self.target.name}.castorlab-",
                                                   suffix=".tmp"))
        return self.temporary

    def __exit__(self, kind, value, traceback) -> bool:
        try:
            if kind is None:
                self._commit()
        finally:
            if self.temporary is not None and self.temporary.exists():
                shutil.rmtree(self.temporary, ignore_errors=True)
        return False

    def _commit(self) -> None:
        temporary, target = self.temporary, self.target
        names = sorted(entry.name for entry in temporary.iterdir())
        for name in names:
            entry = temporary / name
            if entry.is_symlink() or not entry.is_file():
                raise _error(f"{self.option} {target}: the report made {name!r}, which is not a plain file")
            destination = (target / name)
            if destination.resolve() in self.protect or (target / name).absolute() in self.protect:
                raise _error(f"{self.option} {target}: would replace {name}, a file of the input; not written")
        self._check()   # again: the folder may have changed while the report was drawn
        mask = umask()
        with _signals_held():
            if not target.exists() or not (self.force and self.foreign()):
                (temporary / MARKER).write_text("".join(f"{n}\n" for n in names))
                os.chmod(temporary / MARKER, 0o666 & ~mask)
                os.chmod(temporary, 0o777 & ~mask)
                if target.exists():
                    old = Path(tempfile.mkdtemp(dir=temporary.parent, prefix=f".{target.name}.castorlab-old-",
                                                suffix=".tmp"))
                    os.rmdir(old)
                    os.rename(target, old)
                    os.rename(temporary, target)
                    shutil.rmtree(old, ignore_errors=True)
                else:
                    os.rename(temporary, target)
                self.temporary = None
                return
            # --force into a folder with other files: move each file in (a link is replaced, never followed)
            marker = target / MARKER
            known = set(marker.read_text(errors="replace").splitlines()) if marker.is_file() else set()
            for name in names:
                destination = target / name
                if destination.is_dir() and not destination.is_symlink():
                    raise _error(f"{self.option} {target}: {name} is a folder there; not replaced")
                os.replace(temporary / name, destination)
            if marker.is_symlink():
                marker.unlink()
            with atomic_file(marker, self.option) as stream:
                stream.write("".join(f"{n}\n" for n in sorted(known | set(names))))
