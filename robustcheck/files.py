"""Writing files without touching anything that is not robustcheck's: the one scheme for every command.

Every command that writes files goes through this module: ``generate``
(a graph file), ``simulate --plot`` and ``replay --plot`` (a figure),
``sweep`` (a report), ``report`` / ``--report DIR`` and ``paper --out DIR``
(a directory of files). The rules:

* **Nothing is followed.** A file is written to a temporary file created
  with ``O_CREAT | O_EXCL | O_NOFOLLOW`` in the output directory (opened
  once; every name inside it is reached relative to that descriptor), then
  renamed over its name with ``os.replace`` (or, when nothing may be
  replaced, hard-linked to it, which fails if anything appeared there
  meanwhile). A symbolic link at a target name is replaced itself (with
  ``force``; :func:`write_file` can be told to refuse it instead), never
  written through, and files are read for their hashes with ``O_NOFOLLOW``.
  A file that is replaced keeps its permission bits, and one the user may
  not write is not replaced.
* **Nothing the user had is replaced without asking.** A single file that
  exists is refused unless ``force``. In an output directory, a file of one
  of the command's own names is replaced only when a manifest written by the
  same command records its SHA-256 and the file still has it (the command's
  own, unedited output), or with ``force``.
* **Only the command's own names are ever written or deleted.** Each output
  directory has a fixed list of names; a stale output of an earlier run is
  deleted only when its name is on that list and its content is unchanged.
  A manifest can never make robustcheck delete or overwrite another file: it
  is only ever consulted for names on the fixed list.

Refusals and I/O failures raise :class:`~robustcheck.errors.OutputError`
with a one-line message naming the path.
"""

from __future__ import annotations

import errno
import hashlib
import json
import os
import stat
from collections.abc import Iterable, Mapping
from pathlib import Path

from .errors import OutputError

__all__ = ["write_file", "check_file_target", "OutputDirectory", "sha256"]

_NOFOLLOW = getattr(os, "O_NOFOLLOW", 0)
_EXISTS = "already exists; not overwriting it (pass --force to replace it)"
_DIRECTORY = getattr(os, "O_DIRECTORY", 0)


def sha256(payload: bytes) -> str:
    return hashlib.sha256(payload).hexdigest()


def _problem(error: OSError) -> str:
    return error.strerror or str(error)


def _open_directory(directory: Path, create: bool) -> int:
    """A file descriptor of ``directory`` (created when missing)."""
    if create:
        try:
            directory.mkdir(parents=True, exist_ok=True)
        except FileExistsError:
            raise OutputError(f"{directory}: exists and is not a directory") from None
        except OSError as error:
            raise OutputError(f"{directory}: cannot create the directory: {_problem(error)}") from None
    try:
        # The directory is the one the user named (through links in that path, if any);
        # everything inside it is then reached relative to this descriptor, never through a link.
        return os.open(directory, os.O_RDONLY | _DIRECTORY)
    except NotADirectoryError:
        raise OutputError(f"{directory}: exists and is not a directory") from None
    except OSError as error:
        raise OutputError(f"{directory}: cannot open the directory: {_problem(error)}") from None


def _write_at(dir_fd: int, name: str, payload: bytes | Iterable[bytes], shown: str, *, replace: bool = True,
              mode: int | None = None) -> None:
    """Write ``payload`` as ``name`` in the open directory: a fresh temporary file, then a rename.

    ``payload`` is the bytes, or an iterable of chunks written as they come
    (a long proof is streamed, never held in memory whole).

    With ``replace`` false nothing already at ``name`` is replaced (a hard
    link refuses it; where the file system has none, the entry is checked
    just before the rename). ``mode`` sets the new file's permission bits.
    """
    for attempt in range(100):
        temporary = f".{name}.{os.getpid()}.{attempt}.partial"
        try:
            fd = os.open(temporary, os.O_WRONLY | os.O_CREAT | os.O_EXCL | _NOFOLLOW, 0o644, dir_fd=dir_fd)
        except FileExistsError:
            continue
        except OSError as error:
            raise OutputError(f"{shown}: cannot be written: {_problem(error)}") from None
        break
    else:
        raise OutputError(f"{shown}: cannot create a temporary file beside it")
    try:
        with os.fdopen(fd, "wb") as handle:
            if mode is not None:
                os.fchmod(handle.fileno(), mode)
            if isinstance(payload, bytes):
                handle.write(payload)
            else:
                for chunk in payload:
                    handle.write(chunk)
        if replace:
            os.replace(temporary, name, src_dir_fd=dir_fd, dst_dir_fd=dir_fd)
        else:
            try:
                os.link(temporary, name, src_dir_fd=dir_fd, dst_dir_fd=dir_fd, follow_symlinks=False)
            except FileExistsError:
                raise OutputError(f"{shown}: {_EXISTS}") from None
            except OSError:  # no hard links on this file system: check, then rename
                if _entry(dir_fd, name) is not None:
                    raise OutputError(f"{shown}: {_EXISTS}") from None
                os.replace(temporary, name, src_dir_fd=dir_fd, dst_dir_fd=dir_fd)
            else:
                os.unlink(temporary, dir_fd=dir_fd)
    except OutputError:
        try:
            os.unlink(temporary, dir_fd=dir_fd)
        except OSError:
            pass
        raise
    except OSError as error:
        try:
            os.unlink(temporary, dir_fd=dir_fd)
        except OSError:
            pass
        raise OutputError(f"{shown}: cannot be written: {_problem(error)}") from None
    except BaseException:  # a streamed payload failed (or Ctrl-C): no partial file is left behind
        try:
            os.unlink(temporary, dir_fd=dir_fd)
        except OSError:
            pass
        raise


def _probe(dir_fd: int, shown: Path) -> None:
    """Create and remove an empty temporary file in the open directory, or raise OutputError."""
    name = f".robustcheck-probe.{os.getpid()}"
    try:
        fd = os.open(name, os.O_WRONLY | os.O_CREAT | os.O_EXCL | _NOFOLLOW, 0o600, dir_fd=dir_fd)
    except FileExistsError:
        return  # another run of ours is probing: the directory takes new files
    except OSError as error:
        raise OutputError(f"{shown}: cannot write there: {_problem(error)}") from None
    os.close(fd)
    try:
        os.unlink(name, dir_fd=dir_fd)
    except OSError:
        pass


def _entry(dir_fd: int, name: str) -> os.stat_result | None:
    try:
        return os.stat(name, dir_fd=dir_fd, follow_symlinks=False)
    except FileNotFoundError:
        return None


def _read_regular(dir_fd: int, name: str) -> bytes | None:
    """The bytes of ``name`` when it is a regular file (never through a link), else None."""
    try:
        fd = os.open(name, os.O_RDONLY | _NOFOLLOW, dir_fd=dir_fd)
    except OSError:
        return None
    with os.fdopen(fd, "rb") as handle:
        if not stat.S_ISREG(os.fstat(handle.fileno()).st_mode):
            return None
        return handle.read()


def check_file_target(path: str | os.PathLike, force: bool, *, links: bool = True) -> None:
    """Refuse (OutputError) to write ``path`` when it exists and ``force`` is false, or its folder is missing.

    With ``links`` false a symbolic link at ``path`` is refused even with
    ``force``. A file the user may not write is refused as well.
    """
    target = Path(path)
    if os.path.lexists(target):
        if target.is_symlink() and not links:
            raise OutputError(f"{target}: is a symbolic link; not writing through it or replacing it")
        if target.is_dir() and not target.is_symlink():
            raise OutputError(f"{target}: is a directory")
        if not force:
            raise OutputError(f"{target}: {_EXISTS}")
        if target.is_file() and not target.is_symlink() and not os.access(str(target), os.W_OK):
            # Writing in place would be refused; replacing the file must be refused too.
            raise OutputError(f"{target}: cannot be written: {os.strerror(errno.EACCES)}")
    parent = target.parent if str(target.parent) else Path(".")
    if not parent.is_dir():
        raise OutputError(f"{target}: cannot be written: {os.strerror(errno.ENOENT)} (the folder {parent} does "
                          "not exist)")


def write_file(path: str | os.PathLike, payload: bytes | str | Iterable[bytes], *, force: bool = False,
               links: bool = True) -> str:
    """Write one file safely (module docstring); return its path.

    ``payload`` may be an iterable of byte chunks, written as they come (a
    certification proof is streamed this way); the file appears under its
    name only once the last chunk is written.

    Without ``force`` nothing at ``path`` is ever replaced, even a file that
    appears while this runs. With ``force`` a file there is replaced whole
    (keeping its permission bits), and a symbolic link there is replaced
    itself, or refused when ``links`` is false.

    Raises
    ------
    OutputError
        The path exists (without ``force``), is a directory or a refused
        link, may not be written, or cannot be written.
    """
    target = Path(path)
    check_file_target(target, force, links=links)
    data: bytes | Iterable[bytes] = payload.encode("utf-8") if isinstance(payload, str) else payload
    parent = target.parent if str(target.parent) else Path(".")
    dir_fd = _open_directory(parent, create=False)
    try:
        entry = _entry(dir_fd, target.name)
        if entry is not None and not force:  # appeared since the check
            raise OutputError(f"{target}: {_EXISTS}")
        if entry is not None and stat.S_ISLNK(entry.st_mode) and not links:
            raise OutputError(f"{target}: is a symbolic link; not writing through it or replacing it")
        mode = stat.S_IMODE(entry.st_mode) if entry is not None and stat.S_ISREG(entry.st_mode) else None
        _write_at(dir_fd, target.name, data, str(target), replace=force, mode=mode)
    finally:
        os.close(dir_fd)
    return str(target)


class OutputDirectory:
    """A directory a command writes a fixed set of files into, with a manifest of what it wrote.

    Parameters
    ----------
    path
        The directory (created when missing).
    names
        Every file name the command may ever write here (its fixed list).
    manifest
        The manifest's file name.
    kind
        Recorded in the manifest; a manifest of another kind is not ours.
    exclusive
        When true the directory may hold nothing but the command's own files
        (anything else needs ``force``, and is then left alone); when false
        other files are simply left alone.
    """

    def __init__(self, path: str | os.PathLike, *, names: Iterable[str], manifest: str, kind: str,
                 exclusive: bool) -> None:
        self.path = Path(path)
        self.names = frozenset(names)
        self.manifest, self.kind, self.exclusive = manifest, kind, exclusive

    def _recorded(self, dir_fd: int) -> dict[str, str] | None:
        """The manifest's name -> SHA-256 (empty without a manifest), or None when the file there is not ours."""
        if _entry(dir_fd, self.manifest) is None:
            return {}
        data = _read_regular(dir_fd, self.manifest)
        try:
            parsed = json.loads((data or b"").decode("utf-8"))
            files = parsed["files"]
            if parsed.get("kind") != self.kind or not isinstance(files, Mapping):
                return None
            return {str(k): str(v) for k, v in files.items()}
        except (ValueError, AttributeError, KeyError, TypeError):
            return None

    def _survey(self, dir_fd: int) -> tuple[set[str], list[str], list[str]]:
        """(own unedited files, own names holding something else, foreign entries)."""
        manifest = self._recorded(dir_fd)
        recorded = manifest or {}
        ours, blocked, foreign = set(), [], []
        for entry in sorted(os.listdir(dir_fd)):
            if entry == self.manifest:
                if manifest is None:
                    blocked.append(entry)  # someone else's file, a link or a folder where the manifest goes
                continue
            if entry not in self.names:
                foreign.append(entry)
                continue
            content = _read_regular(dir_fd, entry)
            if content is not None and recorded.get(entry) == sha256(content):
                ours.add(entry)
            else:
                blocked.append(entry)
        return ours, blocked, foreign

    def check(self, force: bool) -> None:
        """Raise OutputError unless the directory may be written: before a long computation, so none is wasted.

        Besides the rules of the module docstring, it proves that the
        directory (or, when it does not exist yet, its nearest existing
        ancestor) can really hold a new file, by creating and removing an
        empty temporary file there: permission bits do not tell (root, sysfs,
        procfs, read-only mounts).
        """
        if not os.path.lexists(self.path):
            ancestor = self.path.parent
            while not os.path.lexists(ancestor) and ancestor != ancestor.parent:
                ancestor = ancestor.parent
            dir_fd = _open_directory(ancestor, create=False)
            try:
                _probe(dir_fd, self.path)
            finally:
                os.close(dir_fd)
            return
        dir_fd = _open_directory(self.path, create=False)
        try:
            _probe(dir_fd, self.path)
            _, blocked, foreign = self._survey(dir_fd)
        finally:
            os.close(dir_fd)
        if force:
            return
        if blocked:
            shown = ", ".join(blocked[:3]) + (f" and {len(blocked) - 3} more" if len(blocked) > 3 else "")
            raise OutputError(f"{self.path}: {shown} already exist and are not this command's unedited output; "
                              "not overwriting them (pass --force to replace them)")
        if foreign and self.exclusive:
            shown = ", ".join(foreign[:3]) + (f" and {len(foreign) - 3} more" if len(foreign) > 3 else "")
            raise OutputError(f"{self.path}: the directory holds files robustcheck did not write ({shown}); "
                              "choose an empty or new directory, or pass --force to write into it (only "
                              "robustcheck's own file names are replaced; nothing else is touched)")

    def write(self, files: Mapping[str, bytes], *, force: bool = False) -> list[str]:
        """Write ``files`` (each name on the fixed list), remove stale own outputs, record the manifest.

        Returns the paths written, the manifest last.
        """
        unknown = sorted(set(files) - self.names)
        if unknown:
            raise ValueError(f"not on this output directory's list of names: {', '.join(unknown)}")
        self.check(force)
        dir_fd = _open_directory(self.path, create=True)
        try:
            ours, _, _ = self._survey(dir_fd)
            for name, payload in files.items():
                _write_at(dir_fd, name, payload, str(self.path / name))
            for stale in sorted(ours - set(files)):
                os.unlink(stale, dir_fd=dir_fd)
            manifest = {"kind": self.kind, "files": {name: sha256(payload) for name, payload in sorted(files.items())}}
            _write_at(dir_fd, self.manifest, (json.dumps(manifest, indent=2, sort_keys=True) + "\n").encode(),
                      str(self.path / self.manifest))
        finally:
            os.close(dir_fd)
        return [str(self.path / name) for name in files] + [str(self.path / self.manifest)]
