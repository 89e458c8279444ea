"""Safe outputs at the edge of the command line.

Everything the commands write goes through here (streams: :func:`atomic_file`;
exporters that want a file name, such as the wedge's CAD kernel: :func:`atomic_path`;
folders: :class:`OutputFolder`), and :func:`check_outputs` checks every output option
of a command before the command imports or computes anything, so that every output

- is whole: a file is written to a temporary file beside it and renamed into
  place; a report folder is built in a temporary folder beside the target and
  moved into place when complete, so an interrupted run never leaves a folder
  that mixes two runs;
- touches nothing outside: a symbolic link at the target is never written
  through (it is refused), a read-only file is not replaced, a device or a pipe
  is written in place (never replaced), and a folder that holds files castorlab
  did not make is refused unless ``--force``; castorlab removes only regular
  files it can show it wrote (the marker :data:`MARKER` holds each one's size and
  SHA-256), never a folder and never a file a forged marker lists;
- fails with the file's name: a full disk, a missing or read-only folder is one
  line about the file the user named, never about a hidden temporary file;
- has the user's file mode (``0o666 & ~umask``, folders ``0o777 & ~umask``),
  not the 0600 of temporary files;
- leaves no temporary file behind on an error, Ctrl-C or SIGTERM (the command
  line turns SIGTERM into an exception, :class:`Terminated`, so clean-up runs).

The numeric core and :mod:`castorlab.report` know nothing of this: the report
is drawn into the folder :class:`OutputFolder` hands out.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import signal
import stat
import sys
import tempfile
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Literal

__all__ = ["Terminated", "check_file_target", "check_outputs", "atomic_file", "atomic_path", "write_bytes",
           "OutputFolder", "MARKER", "OUTPUT_OPTIONS", "FOLDER_COMMANDS", "umask"]

#: the list of files castorlab wrote into an output folder, each with its size and SHA-256 (so that a
#: rerun may replace them, and only them)
MARKER = ".castorlab-output"
#: the marker's first line: what the lines below it hold
_MARKER_HEAD = "# castorlab output: sha256 size name"
#: argparse dest -> option, of every option of any command that names a file it writes
OUTPUT_OPTIONS = {"out": "--out", "chart": "--chart", "plot": "--plot", "trajectory": "--trajectory", "run": "--run",
                  "mjcf": "--mjcf", "urdf": "--urdf"}
#: commands whose ``--out`` is a folder (an :class:`OutputFolder`), not a file
FOLDER_COMMANDS = frozenset({"report", "analyze"})
#: (command, dest) -> the suffix of a second file written beside that output (the chart's data)
_COMPANIONS = {("design", "chart"): ".csv"}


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


def check_file_target(path, option: str, probe: bool = False) -> Path:
    """``path`` as a Path if it may be written as a new or replaced file, else a ParameterError.

    Refused: an empty name, a NUL character, a folder, a symbolic link (never written through), a
    file that is not writable (read-only files are not replaced), a missing parent folder.
    A terminal, ``/dev/null`` or a named pipe is allowed (written in place).

    Parameters
    ----------
    path : path-like or None
        The file to write.
    option : str
        The option that named it (e.g. ``'--out'``), for the message.
    probe : bool, optional
        Also make and remove a temporary file beside it, so that a folder castorlab cannot write
        to (read-only, ``/proc``, a full disk's inodes) is refused now, before the work (default False).

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    if path is None or str(path) == "":
        raise _error(f"{option}: an empty path; give a file name (or omit {option} for standard output)")
    if "\x00" in str(path):
        raise _error(f"{option} {str(path)!r}: a file name cannot hold a NUL character")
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
        what = "is not a folder" if parent.exists() else "does not exist"
        raise _error(f"{option} {path}: the folder {parent} {what}")
    if probe and not _is_special(path):
        with _named(path, option):
            handle, name = tempfile.mkstemp(dir=parent, prefix=f".{path.name}.castorlab-", suffix=".tmp")
            os.close(handle)
            os.unlink(name)
    return path


def check_outputs(args) -> None:
    """Check every output a command's options name, before the command imports or computes anything.

    Each file of :data:`OUTPUT_OPTIONS` (and the data file beside a chart) goes through
    :func:`check_file_target` with a probe; the folder of a :data:`FOLDER_COMMANDS` command through
    :class:`OutputFolder`'s checks. :func:`castorlab.cli.main` calls this for every command.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options; ``args.command`` names the command.
    """
    command = getattr(args, "command", None)
    for dest, option in OUTPUT_OPTIONS.items():
        value = getattr(args, dest, None)
        if not isinstance(value, str):
            continue
        if dest == "out" and command in FOLDER_COMMANDS:
            OutputFolder(value, option, force=bool(getattr(args, "force", False)))
            continue
        path = check_file_target(value, option, probe=True)
        companion = _COMPANIONS.get((command, dest)) if command is not None else None
        if companion:
            check_file_target(path.with_suffix(companion), f"{option} (its {companion[1:].upper()})")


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

    Without it ``--out /proc/x`` said "No such file or directory: /proc/.x.castorlab-1a2b.tmp", and
    ``--out /dev/full`` said "No space left on device" naming no file. A closed pipe stays a
    :class:`BrokenPipeError` (the command line ends quietly, as for standard output).
    """
    try:
        yield
    except BrokenPipeError:
        raise
    except OSError as error:
        why = (error.strerror or str(error)).rstrip(".")
        raise _error(f"{option} {path}: cannot write there ({why[0].lower() + why[1:] if why else 'refused'})") \
            from None


class _NamedStream:
    """A stream whose write errors (a full disk, a device that refuses) name the file the user gave."""

    def __init__(self, stream, path, option: str):
        self._stream, self._path, self._option = stream, path, option

    def write(self, data):
        with _named(self._path, self._option):
            return self._stream.write(data)

    def writelines(self, lines):
        with _named(self._path, self._option):
            return self._stream.writelines(lines)

    def flush(self):
        with _named(self._path, self._option):
            return self._stream.flush()

    def __getattr__(self, name):
        return getattr(self._stream, name)


@contextmanager
def _closing_named(stream, path, option: str):
    """Yield ``stream`` as a :class:`_NamedStream`; close it after the block (a close that fails names the file)."""
    try:
        yield _NamedStream(stream, path, option)
    except BaseException:
        try:
            stream.close()
        except OSError:
            pass
        raise
    with _named(path, option):
        stream.close()


@contextmanager
def atomic_path(path, option: str):
    """A temporary file name for an exporter that writes by name; renamed onto ``path`` when the block ends.

    The name ends in the target's suffix (the exporter picks its format by it). The file has
    the user's mode and is removed on any error, Ctrl-C or :class:`Terminated`; a device or a
    named pipe at ``path`` is written in place (the temporary file then lies in the system's
    temporary folder and is copied in), never replaced.

    Parameters
    ----------
    path : path-like
        The file to write.
    option : str
        The option that named it, for messages.

    Yields
    ------
    pathlib.Path
        The temporary file to write (it exists, empty).
    """
    path = check_file_target(path, option)
    special = _is_special(path)
    folder = tempfile.gettempdir() if special else (path.parent if str(path.parent) else Path("."))
    with _named(path, option):
        handle, temporary = tempfile.mkstemp(dir=folder, prefix=f".{path.name}.castorlab-",
                                             suffix=".tmp" + path.suffix)
    try:
        os.fchmod(handle, 0o666 & ~umask())
        os.close(handle)
        with _named(path, option):
            yield Path(temporary)
        if special:
            with _named(path, option), open(temporary, "rb") as source, open(path, "wb") as target:
                shutil.copyfileobj(source, target)
        else:
            check_file_target(path, option)   # nothing planted a link meanwhile
            with _named(path, option):
                os.replace(temporary, path)
    finally:
        try:
            os.unlink(temporary)
        except FileNotFoundError:
            pass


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
    text: dict[str, Any]
    mode, text = ("wb", {}) if binary else ("w", {"newline": ""})
    path = check_file_target(path, option)
    if _is_special(path):   # a terminal, /dev/null or a named pipe: written as it is, streamed, never replaced
        with _named(path, option):
            stream = open(path, mode, **text)
        with _closing_named(stream, path, option) as named:
            yield named
        return
    with atomic_path(path, option) as temporary:
        with _named(path, option):
            stream = open(temporary, mode, **text)
        with _closing_named(stream, path, option) as named:
            yield named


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
        """Entries of the existing target that castorlab cannot show it wrote there.

        An entry is castorlab's when the marker :data:`MARKER` lists it and it is still the regular
        file castorlab wrote: same size, same SHA-256. Folders, links, files the marker does not list
        and files that changed since (or that a copied or forged marker lists) are foreign.

        Returns
        -------
        list of str
            Their names, sorted (the marker file :data:`MARKER` is not among them).
        """
        ours = _proven(self.target)
        marker = self.target / MARKER   # castorlab's own name; a link or a folder there is not castorlab's
        mine = {MARKER} if marker.is_file() and not marker.is_symlink() else set()
        return sorted(entry.name for entry in self.target.iterdir() if entry.name not in mine and entry.name not in ours)

    def __enter__(self) -> Path:
        parent = self.target.parent if str(self.target.parent) else Path(".")
        with _named(self.target, self.option):
            self.temporary = Path(tempfile.mkdtemp(dir=parent, prefix=f".{self.target.name}.castorlab-",
                                                   suffix=".tmp"))
        return self.temporary

    def __exit__(self, kind, value, traceback) -> Literal[False]:
        try:
            if kind is None:
                self._commit()
        finally:
            if self.temporary is not None and self.temporary.exists():
                shutil.rmtree(self.temporary, ignore_errors=True)
        return False

    def _commit(self) -> None:
        temporary, target = self.temporary, self.target
        assert temporary is not None, "committed outside the with block"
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
        proofs = {name: _proof(temporary / name) for name in names}
        with _signals_held():
            if not target.exists() or not (self.force and self.foreign()):
                (temporary / MARKER).write_text(_marker_text(proofs))
                os.chmod(temporary / MARKER, 0o666 & ~mask)
                os.chmod(temporary, 0o777 & ~mask)
                if target.exists():
                    old = Path(tempfile.mkdtemp(dir=temporary.parent, prefix=f".{target.name}.castorlab-old-",
                                                suffix=".tmp"))
                    os.rmdir(old)
                    os.rename(target, old)
                    os.rename(temporary, target)
                    _remove_ours(old, self.option)
                else:
                    os.rename(temporary, target)
                self.temporary = None
                return
            # --force into a folder with other files: move each file in (a link is replaced, never followed)
            marker = target / MARKER
            known = _proven(target)
            for name in names:
                destination = target / name
                if destination.is_dir() and not destination.is_symlink():
                    raise _error(f"{self.option} {target}: {name} is a folder there; not replaced")
                os.replace(temporary / name, destination)
            if marker.is_symlink():
                marker.unlink()
            with atomic_file(marker, self.option) as stream:
                stream.write(_marker_text({**{n: p for n, p in known.items() if n not in proofs}, **proofs}))


def _proof(path: Path) -> tuple[int, str]:
    """(size in bytes, SHA-256 in hex) of a regular file."""
    digest = hashlib.sha256()
    with open(path, "rb") as stream:
        for block in iter(lambda: stream.read(1 << 20), b""):
            digest.update(block)
    return os.stat(path).st_size, digest.hexdigest()


def _marker_text(proofs: dict) -> str:
    lines = [_MARKER_HEAD] + [f"{digest} {size} {name}" for name, (size, digest) in sorted(proofs.items())]
    return "\n".join(lines) + "\n"


def _proven(folder: Path) -> dict:
    """Name -> (size, SHA-256) of the files in ``folder`` that its marker shows castorlab wrote.

    A name counts only if its entry is a regular file (not a link, not a folder) whose size and
    SHA-256 are the marker's; a marker that is a link, too large, or of an older castorlab (bare
    names, no proof) shows nothing.
    """
    from castorlab._toml import read_bytes
    from castorlab.constants import MAX_INPUT_FILE_BYTES, MAX_TABLE_FILE_BYTES
    from castorlab.errors import CastorlabError

    marker = folder / MARKER
    if marker.is_symlink() or not marker.is_file():
        return {}
    try:
        text = read_bytes(marker, what="output marker").decode("utf-8", errors="replace")
    except (CastorlabError, OSError):   # unreadable or larger than MAX_INPUT_FILE_BYTES: it shows nothing
        return {}
    lines = text.splitlines()
    if not lines or lines[0] != _MARKER_HEAD or len(text) > MAX_INPUT_FILE_BYTES:
        return {}
    proven = {}
    for line in lines[1:]:
        parts = line.split(" ", 2)
        if len(parts) != 3 or not parts[1].isdigit() or "/" in parts[2] or parts[2] in ("", ".", "..", MARKER):
            continue
        digest, size, name = parts[0], int(parts[1]), parts[2]
        entry = folder / name
        try:
            info = os.lstat(entry)
        except (OSError, ValueError):
            continue
        if not stat.S_ISREG(info.st_mode) or info.st_size != size or size > MAX_TABLE_FILE_BYTES:
            continue
        if _proof(entry) == (size, digest):
            proven[name] = (size, digest)
    return proven


def _remove_ours(folder: Path, option: str) -> None:
    """Remove the files of an old output that castorlab can show it wrote, then the folder if nothing else is left.

    Anything else (a file that appeared or changed since the check, a folder) is kept where it is,
    and the command line says where.
    """
    for name in _proven(folder):
        os.unlink(folder / name)
    marker = folder / MARKER
    if marker.is_file() and not marker.is_symlink():
        os.unlink(marker)
    try:
        os.rmdir(folder)
    except OSError:
        kept = sorted(entry.name for entry in folder.iterdir())
        sys.stderr.write(f"castorlab: warning: {option}: kept {', '.join(kept[:3])}"
                         f"{' and more' if len(kept) > 3 else ''} in {folder}, which castorlab did not write\n")
