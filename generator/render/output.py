"""Stage 6 — output: the in-memory tree written atomically, with a manifest; and `check`.

Each generated folder under `--out` (one per robot, one per message package) carries a
manifest of the files the tool wrote there. A file is rewritten only when its bytes
change (colcon then rebuilds only what changed), always through a temporary file and a
rename (a reader or a crash never sees half a file). Files that an earlier run generated
and this run no longer produces are removed — only if they still hold what was generated.
Nothing outside the folder, and nothing the tool did not write, is ever touched: every
target is checked before the first write (links, files in the way that no manifest lists),
and a refused location writes nothing at all.

Crash safety (SIGKILL at any point): every file is its old or its new version; the manifest
lists a file before it is first written, so the next run still knows it; temporary files
left by a killed run are removed by the next one.
"""

from __future__ import annotations

import contextlib
import difflib
import hashlib
import json
import os
import re
import secrets
import shutil
import stat
import tempfile
import zlib
from collections import Counter
from collections.abc import ItemsView, Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from generator import __version__
from generator.base.errors import MulinexError
from generator.base.hash_memo import read_regular

MANIFEST = ".mulinex-gen-manifest.json"


class OutputError(MulinexError):
    """The output location is unsafe or unwritable (usage error)."""


Row = tuple[str, str, str, int, int]  # path, file holding it, sha256 or "", offset, length


class SpooledFiles(Mapping[str, bytes]):
    """Files on disk (parked in a spool file, or an output folder found up to date), read back
    when written or compared: a run over many robots then holds neither their bytes nor a
    dictionary of their names, only one compressed listing per robot (memory stays flat, and
    a worker process hands back a few hundred bytes)."""

    def __init__(self, rows: list[Row], spool: str | None = None) -> None:
        """`rows` (offset -1: the whole file; a sha256 is given for files read where another
        program may change them); with `spool`, rows that are the parts of that one file, one
        after the other from its start, with no sha256 (`spooled`): listed as names and
        lengths only, which costs a fifth of JSON rows to write and to read."""
        self._count = len(rows)
        self._spool = spool
        self._kept = spool is not None  # the spool file is there (until `release`)
        self._packed = spool is not None and all("\0" not in row[0] for row in rows)
        if self._packed:
            text = "\0".join(f"{row[0]}\0{row[4]}" for row in rows)
            self._listing = zlib.compress(text.encode("utf-8", "surrogatepass"), 1)
        else:
            self._listing = zlib.compress(json.dumps(rows).encode(), 1)

    @classmethod
    def of_files(cls, names: Mapping[str, str], digests: Mapping[str, str]) -> SpooledFiles:
        """Whole files (path -> file), each expected to have its sha256 of `digests`."""
        return cls([(rel, name, digests[rel], -1, -1) for rel, name in names.items()])

    def _rows(self) -> list[Row]:
        if not self._packed:
            return [tuple(row) for row in json.loads(zlib.decompress(self._listing))]
        name = self._spool or ""
        parts = zlib.decompress(self._listing).decode("utf-8", "surrogatepass").split("\0")
        rows: list[Row] = []
        offset = 0
        for rel, size in zip(parts[0::2], parts[1::2], strict=False):  # "" for no file
            rows.append((rel, name, "", offset, int(size)))
            offset += int(size)
        return rows

    @staticmethod
    def _read(rel: str, name: str, digest: str, offset: int, length: int) -> bytes:
        with open(name, "rb") as f:
            if offset >= 0:
                f.seek(offset)
            content = f.read(length)
        if digest and sha256(content) != digest:
            raise OutputError(f"{name} changed while mulinex-gen was running; run it again")
        return content

    def __getitem__(self, rel: str) -> bytes:
        for row in self._rows():
            if row[0] == rel:
                return self._read(*row)
        raise KeyError(rel)

    def __iter__(self) -> Iterator[str]:
        return iter([row[0] for row in self._rows()])

    def release(self) -> None:
        """Remove the spool file of a spooled set (its contents can no longer be read, its
        names still can); a set read from an output folder is left as it is."""
        if self._spool is not None and self._kept:
            with contextlib.suppress(OSError):
                os.unlink(self._spool)
            self._kept = False

    def __len__(self) -> int:
        return self._count

    def items(self) -> ItemsView[str, bytes]:
        return _SpooledItems(self)


class _SpooledItems(ItemsView[str, bytes]):
    """(path, content) pairs, the listing decompressed once, a spool file read once (its
    files lie one after the other in it)."""

    _mapping: SpooledFiles

    def __iter__(self) -> Iterator[tuple[str, bytes]]:
        spool: tuple[str, bytes] = ("", b"")  # the spool file last read, its bytes
        for row in self._mapping._rows():
            rel, name, digest, offset, length = row
            if offset < 0 or digest:
                yield rel, self._mapping._read(*row)
                continue
            if spool[0] != name:
                with open(name, "rb") as f:
                    spool = (name, f.read())
            yield rel, spool[1][offset:offset + length]


class Spool:
    """A private temporary folder for rendered files, made when first asked for (a run whose
    robots are all up to date renders nothing) and removed on leaving the `with` block."""

    def __init__(self) -> None:
        self._root: Path | None = None

    @property
    def root(self) -> Path:
        if self._root is None:
            self._root = Path(tempfile.mkdtemp(prefix="mulinex-gen-spool-"))
        return self._root

    def __enter__(self) -> Spool:
        return self

    def __exit__(self, *exc: object) -> None:
        if self._root is not None:
            shutil.rmtree(self._root, ignore_errors=True)


def spooled(root: Path, output: OutputSet) -> OutputSet:
    """`output` with its files moved into the spool folder `root`: one file per set, the
    files one after the other (one file to create and remove per robot, not one per file:
    removing files is slow on a file system that discards freed blocks)."""
    fd, name = tempfile.mkstemp(dir=root)  # a string: pathlib would intern every unique name
    rows: list[Row] = []
    offset = 0
    try:
        for rel, content in output.files.items():
            rows.append((rel, name, "", offset, len(content)))
            offset += len(content)
        _write_all(fd, list(output.files.values()))
    finally:
        os.close(fd)
    return OutputSet(output.folder, SpooledFiles(rows, name), output.inputs, output.verified)


_IOV = max(16, min(os.sysconf("SC_IOV_MAX"), 1024))  # buffers per writev (POSIX: 16 or more)


def _write_all(fd: int, chunks: list[bytes]) -> None:
    """`chunks` one after the other into `fd`, in a few system calls for all of them (written
    one by one through a buffer they cost three times as much)."""
    views = [memoryview(c) for c in chunks if c]
    start = 0
    while start < len(views):
        done = os.writev(fd, views[start:start + _IOV])
        while start < len(views) and done >= len(views[start]):
            done -= len(views[start])
            start += 1
        if done:  # a part of one buffer written
            views[start] = views[start][done:]


@dataclass(frozen=True)
class OutputSet:
    folder: str  # one path component below --out
    files: Mapping[str, bytes]  # path below the folder -> content (manifest excluded)
    # What the files were generated from (render/fresh.py), recorded in the manifest; None:
    # not recorded, so the next run describes the robot again.
    inputs: Mapping[str, object] | None = None
    # Read from disk and found to be what the manifest lists (render/fresh.py): `check` has
    # nothing left to compare.
    verified: bool = field(default=False, compare=False)

    def with_manifest(self) -> dict[str, bytes]:
        entries = {p: sha256(c) for p, c in self.files.items()}
        return {**self.files, MANIFEST: manifest_bytes(entries, self.inputs)}


class Paths:
    """Paths below --out (`folder/rel`), held compressed per folder: a run over many robots
    reports every file it wrote without keeping a string per file."""

    __hash__ = None  # type: ignore[assignment]

    def __init__(self) -> None:
        self._blocks: list[tuple[str, bytes, int]] = []  # folder, its paths, how many

    def add(self, folder: str, rels: list[str]) -> None:
        if rels:
            self._blocks.append((folder, zlib.compress("\0".join(rels).encode(), 1), len(rels)))

    def __iter__(self) -> Iterator[str]:
        for folder, blob, _ in self._blocks:
            for rel in zlib.decompress(blob).decode().split("\0"):
                yield f"{folder}/{rel}"

    def __len__(self) -> int:
        return sum(n for _, _, n in self._blocks)

    def by_folder(self) -> dict[str, int]:
        counts: dict[str, int] = {}
        for folder, _, n in self._blocks:
            counts[folder] = counts.get(folder, 0) + n
        return counts

    def __add__(self, other: Iterable[str]) -> list[str]:
        return [*self, *other]

    def __eq__(self, other: object) -> bool:
        return isinstance(other, list | Paths) and list(self) == list(other)

    def __repr__(self) -> str:
        return f"Paths({list(self)!r})"


@dataclass
class Report:
    written: Paths = field(default_factory=Paths)
    unchanged: Paths = field(default_factory=Paths)
    removed: list[str] = field(default_factory=list)
    kept: list[str] = field(default_factory=list)  # obsolete but modified by hand: left alone
    cleaned: list[str] = field(default_factory=list)  # temporary files of a killed run


@dataclass(frozen=True)
class Difference:
    path: str  # relative to --out
    kind: str  # missing | changed | obsolete
    diff: str


def safe_folder(out: Path, folder: str) -> Path:
    if not folder or folder in (".", "..") or "/" in folder or "\\" in folder \
            or not folder.isprintable():
        raise OutputError(f"unsafe output folder name {folder!r}")
    if out.exists() and not out.is_dir():
        raise OutputError(f"{out} is not a directory")
    target = out / folder
    link = target.is_symlink()
    try:
        root = out.resolve()
        # a plain name that is no link resolves to `root / folder`: only a link is followed
        inside = not link or target.resolve().is_relative_to(root)
    except (OSError, RuntimeError) as exc:  # a loop of symbolic links
        raise OutputError(f"cannot resolve {target}: {exc}") from exc
    if link or not inside:
        raise OutputError(f"{target} leads outside {out}; remove the link")
    if target.exists() and not target.is_dir():
        raise OutputError(f"{target} is not a directory; move it away")
    return target


def safe_file(folder: Path, rel: str, checked: set[str] | None = None) -> Path:
    """`folder / rel` when it stays inside `folder` through real directories; `checked`
    remembers the directories found safe, for the next files of the same folder."""
    return Path(safe_path(os.fspath(folder), rel, checked))


def safe_path(folder: str, rel: str, checked: set[str] | None = None) -> str:
    """safe_file on strings (a check of a fleet looks up every file it lists: pathlib's
    parsing of each name costs more than reading the file)."""
    parts = _parts(rel)
    probe = folder
    for part in parts[:-1]:
        probe = f"{probe}/{part}"
        if checked is not None and probe in checked:
            continue
        try:
            mode: int | None = os.lstat(probe).st_mode
        except (FileNotFoundError, NotADirectoryError):
            mode = None
        if mode is not None and stat.S_ISLNK(mode):
            raise OutputError(f"{probe} is a symbolic link; mulinex-gen does not write "
                              "through links")
        if mode is not None and not stat.S_ISDIR(mode):
            raise OutputError(f"{probe} is not a directory; move it away")
        if checked is not None:
            checked.add(probe)
    return f"{folder}/{'/'.join(parts)}"


def _below(folder: str, rel: str) -> str:
    """`folder/rel` for a folder that does not exist (nothing to look up on the way): what
    safe_path gives then, at the cost of a few substring tests for a plain path."""
    probe = f"/{rel}/"
    if "\0" in rel or "//" in probe or "/./" in probe or "/../" in probe:
        return f"{folder}/{'/'.join(_parts(rel))}"  # refused, or to be normalised
    return f"{folder}/{rel}"


def _parts(rel: str) -> list[str]:
    """The components of the generated path `rel`, refused when it could leave its folder."""
    parts = [part for part in rel.split("/") if part not in ("", ".")]
    if rel.startswith("/") or ".." in parts or not parts or "\0" in rel:
        raise OutputError(f"unsafe generated path {rel!r}")
    return parts


def read_manifest(folder: Path) -> dict[str, str]:
    """path -> sha256 of what the last run generated here ({} when absent or unreadable).

    The manifest is the tool's own data but lives in the user's tree: whatever it says, no
    entry leaves the folder (`safe_file`), and only files whose bytes still have the listed
    hash are ever removed. A file inside the folder whose hash matches an entry cannot be
    told apart from a generated one: editing the manifest to list a file is a way to hand it
    to mulinex-gen. A manifest that is a symbolic link is not read.
    """
    data = read_manifest_data(folder)
    files = data.get("files", {}) if data is not None else {}
    if not isinstance(files, dict):
        return {}
    return {k: v for k, v in files.items() if isinstance(k, str) and isinstance(v, str)}


def read_manifest_data(folder: Path) -> dict[str, Any] | None:
    """The whole manifest of `folder` (None when absent, unreadable or a symbolic link)."""
    path = folder / MANIFEST
    try:
        if path.is_symlink():
            return None
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError, RecursionError):
        return None
    return data if isinstance(data, dict) else None


def manifest_bytes(entries: Mapping[str, str],
                   inputs: Mapping[str, object] | None = None) -> bytes:
    manifest: dict[str, object] = {"generator": "mulinex-gen", "version": __version__,
                                   "files": dict(sorted(entries.items()))}
    if inputs is not None:
        manifest["inputs"] = inputs
    return (json_pretty(manifest) + "\n").encode()


def json_pretty(value: object, pad: str = "") -> str:
    """json.dumps(value, indent=2, sort_keys=True), written with the C encoder for every
    leaf: with `indent`, json encodes in Python, and a check of a fleet renders each folder's
    manifest to compare it with the file (tests/unit/test_output.py compares the two)."""
    if type(value) is str:  # most leaves: what the encoder does with a str, called directly
        return _JSON_STR(value)
    if isinstance(value, dict) and value and all(isinstance(k, str) for k in value):
        inner = pad + "  "
        items = ",\n".join(f"{inner}{_JSON_STR(k)}: {json_pretty(v, inner)}"
                           for k, v in sorted(value.items()))
        return f"{{\n{items}\n{pad}}}"
    if isinstance(value, list | tuple) and value:
        inner = pad + "  "
        items = ",\n".join(f"{inner}{json_pretty(v, inner)}" for v in value)
        return f"[\n{items}\n{pad}]"
    if isinstance(value, dict | list | tuple) and value:  # keys json would convert
        return json.dumps(value, indent=2, sort_keys=True).replace("\n", "\n" + pad)
    return _JSON_LEAF(value)


_JSON_LEAF = json.JSONEncoder(sort_keys=True).encode
_JSON_STR = json.encoder.encode_basestring_ascii  # _JSON_LEAF of a str (ensure_ascii)


def _without_inputs(manifest: bytes) -> object:
    """A manifest as `check` compares it: the input record is a cache of the tool's, not
    output (a refactored tool or another checkout re-describes, and finds the same files)."""
    try:
        data = json.loads(manifest)
    except (ValueError, RecursionError):
        return manifest
    if isinstance(data, dict):
        data.pop("inputs", None)
    return data


def sha256(content: bytes) -> str:
    return hashlib.sha256(content).hexdigest()


def _current(path: str | Path) -> bytes | None:
    """The bytes of the regular file at `path`, None for anything else (absent, a symbolic
    link, a directory, a FIFO)."""
    found = read_regular(path)
    return None if found is None else found[1]


def atomic_write(path: str | Path, content: bytes, sync: bool = True) -> None:
    tmp = _stage(path, content, sync)
    try:
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def _stage(path: str | Path, content: bytes, sync: bool = False) -> str:
    """`content` in a temporary file next to `path` (its name is what `_TEMP` matches): one
    exclusive open (mkstemp's name generator and a chmod by path cost more than the write)."""
    head, name = os.path.split(os.fspath(path))
    for _ in range(100):
        tmp = os.path.join(head, f".{name}.{secrets.token_hex(4)}.tmp")
        try:
            fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_CLOEXEC", 0),
                         0o600)
        except FileExistsError:
            continue
        except FileNotFoundError:  # the first file of a new directory
            os.makedirs(head, exist_ok=True)
            continue
        break
    else:
        raise FileExistsError(f"no free temporary name next to {path}")
    try:
        _write_fd(fd, content, sync)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
    return tmp


def _write_fd(fd: int, content: bytes, sync: bool = False, chmod: bool = True) -> None:
    """`content` into the new file `fd`, mode 0644 whatever the umask (`chmod` False: it was
    created so), then closed."""
    try:
        view = memoryview(content)
        while view:
            view = view[os.write(fd, view):]
        if sync:
            os.fsync(fd)
        if chmod:
            os.fchmod(fd, 0o644)
    finally:
        os.close(fd)


def _creates_0644(directory: str) -> bool:
    """True when a file created with mode 0644 in `directory` (a folder the tool has just
    made, as every folder below it) gets exactly 0644: the umask clears none of its bits and
    the folder has no default ACL (which would stand in for the umask). Anything unknown
    (no /proc, no extended attributes) means False: each file is then chmod-ed."""
    try:
        with open("/proc/self/status", encoding="ascii") as f:
            umask = next(int(line.split()[1], 8) for line in f if line.startswith("Umask:"))
        return not umask & 0o644 and "system.posix_acl_default" not in os.listxattr(directory)
    except (OSError, ValueError, IndexError, StopIteration, AttributeError):
        return False


def _discard(staged: list[tuple[str, str]]) -> None:
    for tmp, _ in staged:
        with contextlib.suppress(OSError):
            os.unlink(tmp)


# atomic_write's temporary files: `.<name>.<8 characters of mkstemp>.tmp`
_TEMP = re.compile(r"\.(?P<name>.+)\.[a-z0-9_]{8}\.tmp")


@dataclass(frozen=True)
class _Folder:
    """One output set, checked: where each file goes, before anything is written."""

    name: str
    folder: Path
    files: Mapping[str, bytes]  # manifest excluded
    paths: dict[str, str]  # below `folder` (strings: pathlib would parse every name)
    old: dict[str, str]
    inputs: Mapping[str, object] | None
    new: bool = False  # the folder does not exist: written whole in a temporary sibling


def _prepare(out: Path, output: OutputSet) -> _Folder:
    folder = safe_folder(out, output.folder)
    base = os.fspath(folder)
    if not folder.exists():  # a new folder: nothing in the way, no directory to look at
        paths = {rel: _below(base, rel) for rel in [*output.files, MANIFEST]}
        return _Folder(output.folder, folder, output.files, paths, {}, output.inputs, True)
    old = read_manifest(folder)
    checked: set[str] = set()
    paths = {rel: safe_path(base, rel, checked) for rel in [*output.files, MANIFEST]}
    for rel, path in paths.items():
        if os.path.islink(path):
            raise OutputError(f"{path} is a symbolic link; mulinex-gen does not write "
                              "through links")
        if os.path.exists(path) and not os.path.isfile(path):
            raise OutputError(f"{path} is in the way of a generated file; move it away")
        if rel == MANIFEST or rel in old:
            continue
        current = _current(path)
        if current is not None and current != output.files[rel]:
            raise OutputError(f"{path} exists but mulinex-gen did not generate it (it is not "
                              f"in {folder / MANIFEST}); move it away to generate it")
    return _Folder(output.folder, folder, output.files, paths, old, output.inputs)


BATCH = 64  # output folders staged, then flushed by one sync, then renamed into place


def write(out: Path, sets: list[OutputSet], consume: bool = False) -> Report:
    """Write every output set below `out`; with `consume`, the spool file of a spooled set is
    removed as soon as its folder is staged (before the batch's sync: a file removed before it
    reaches the disk costs no write there), and the set can no longer be read.

    Every target is checked first (folders and paths inside `out`, no symbolic link on the
    way, no file in the way that the tool did not generate), so a refused location writes
    nothing at all. Then by batches of folders: per folder a manifest that already lists the
    files this run adds (a run killed half-way leaves no file the next run does not know),
    stale temporary files of killed runs removed, every changed file staged next to its
    target; one sync for the whole batch; then per folder the renames, obsolete files removed,
    the final manifest. Only a batch's folders are held in memory at a time (the first as
    checked, the others checked again just before they are written). Runs writing into the
    same folder at the same time are not supported.
    """
    folders = [output.folder for output in sets]
    twice = sorted(f for f, n in Counter(folders).items() if n > 1)
    if twice:
        raise OutputError(f"several descriptions generate {', '.join(twice)} below {out} "
                          "(robots with the same name); give each robot its own name")
    # the first batch as checked here (nothing is written in between), the others again
    first = [_prepare(out, output) for output in sets[:BATCH]]
    for output in sets[BATCH:]:
        _prepare(out, output)
    report = Report()
    try:
        _remove_stale_folders(out, set(folders), report)
        for start in range(0, len(sets), BATCH):
            items = first if start == 0 else [_prepare(out, s) for s in sets[start:start + BATCH]]
            first = []
            _write_batch(items, report, consume)
    except OSError as exc:
        raise OutputError(f"cannot write {exc.filename or out}: {exc.strerror or exc}") from exc
    return report


@dataclass
class _Staged:
    """A folder's files staged, not renamed yet."""

    item: _Folder
    pending: list[tuple[str, str]]  # (temporary, target)
    manifest: str | None  # the final manifest's temporary file, when it changes
    changed: bool  # something to flush before the renames
    whole: str | None = None  # a new folder's temporary sibling holding all of it


def _write_batch(items: list[_Folder], report: Report, consume: bool = False) -> None:
    staged: list[_Staged] = []
    try:
        for item in items:
            staged.append(_Staged(item, [], None, False))  # before staging: discarded on error
            _stage_folder(staged[-1], report)
            if consume and isinstance(item.files, SpooledFiles):
                item.files.release()
        if any(s.changed for s in staged):
            # One flush of every staged file, then the renames: on a power loss a renamed
            # file never has empty contents, at one sync per batch instead of one per file.
            os.sync()
        for s in staged:
            _commit_folder(s, report)
    except BaseException:
        for s in staged:
            _discard([*s.pending, *([(s.manifest, s.item.paths[MANIFEST])]
                                    if s.manifest is not None else [])])
            if s.whole is not None:
                shutil.rmtree(s.whole, ignore_errors=True)
        raise


def _stage_folder(staged: _Staged, report: Report) -> None:
    item = staged.item
    files = dict(item.files.items())  # one folder's bytes, each spooled file read once
    if item.new:
        _stage_new_folder(staged, files, report)
        return
    entries = {rel: sha256(content) for rel, content in files.items()}
    manifest_path = item.paths[MANIFEST]
    added = {rel: h for rel, h in entries.items() if rel not in item.old}
    if added:  # flushed with the files below, before any of them is renamed into place
        atomic_write(manifest_path, manifest_bytes({**item.old, **added}), sync=False)
    _remove_stale_temporaries(item, report)
    written: list[str] = []
    unchanged: list[str] = []
    for rel, content in sorted(files.items()):
        path = item.paths[rel]
        if _current(path) == content:
            unchanged.append(rel)
        else:
            staged.pending.append((_stage(path, content), path))
            written.append(rel)
    report.written.add(item.name, written)
    report.unchanged.add(item.name, unchanged)
    final = manifest_bytes(entries, item.inputs)
    if _current(manifest_path) != final:
        staged.manifest = _stage(manifest_path, final)
    staged.changed = bool(added or staged.pending) or staged.manifest is not None


def _stage_new_folder(staged: _Staged, contents: dict[str, bytes], report: Report) -> None:
    """A folder that does not exist yet, whole in a temporary sibling (`.<name>.<8>.tmp`, what
    `_TEMP` matches) with its final manifest: one rename puts all of it in place (a killed run
    leaves no folder, only the sibling, which the next run removes), instead of one per file."""
    item = staged.item
    parent, name = os.path.split(os.fspath(item.folder))
    os.makedirs(parent, exist_ok=True)  # --out itself may be new
    while staged.whole is None:
        whole = os.path.join(parent, f".{name}.{secrets.token_hex(4)}.tmp")
        try:
            os.mkdir(whole)  # the mode of any folder the tool makes (umask)
        except FileExistsError:
            continue
        staged.whole = whole
    made = {whole}
    exact = _creates_0644(whole)  # then no chmod per file
    cut = len(os.fspath(item.folder))  # item.paths: below the folder, checked by _prepare
    files = {**contents,
             MANIFEST: manifest_bytes({rel: sha256(c) for rel, c in contents.items()},
                                      item.inputs)}
    for rel, content in sorted(files.items()):
        path = whole + item.paths[rel][cut:]
        _make_dirs(os.path.dirname(path), made)
        fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_CLOEXEC", 0),
                     0o644 if exact else 0o600)
        _write_fd(fd, content, chmod=not exact)
    report.written.add(item.name, sorted(contents))
    report.unchanged.add(item.name, [])
    staged.changed = True


def _make_dirs(directory: str, made: set[str]) -> None:
    """`directory` and its missing parents below a folder in `made`, each made once (one
    mkdir each: one that exists already is not the tool's, and fails)."""
    if directory not in made:
        _make_dirs(os.path.dirname(directory), made)
        os.mkdir(directory)  # the mode of any folder the tool makes (umask)
        made.add(directory)


def _remove_stale_folders(out: Path, names: set[str], report: Report) -> None:
    """The temporary siblings a killed run left of the new folders it was writing."""
    try:
        entries = list(os.scandir(out))
    except (FileNotFoundError, NotADirectoryError):
        return
    for entry in sorted(entries, key=lambda e: e.name):
        m = _TEMP.fullmatch(entry.name)
        if m and m["name"] in names and entry.is_dir(follow_symlinks=False):
            shutil.rmtree(entry.path)
            report.cleaned.append(entry.name)


def _commit_folder(staged: _Staged, report: Report) -> None:
    item = staged.item
    if staged.whole is not None:
        os.rename(staged.whole, item.folder)  # fails if something appeared there meanwhile
        staged.whole = None
        return
    while staged.pending:
        os.replace(*staged.pending[0])
        staged.pending.pop(0)
    _remove_obsolete(item.folder, item.name, item.old, set(item.files), report)
    if staged.manifest is not None:  # last: once the folder holds what it lists
        os.replace(staged.manifest, item.paths[MANIFEST])
        staged.manifest = None


def _remove_stale_temporaries(item: _Folder, report: Report) -> None:
    """Temporary files a killed run left next to the files it was writing."""
    names: dict[Path, set[str]] = {}
    checked: set[str] = set()
    for rel in [*item.paths, *item.old]:
        try:
            path = safe_file(item.folder, rel, checked)
        except OutputError:
            continue
        names.setdefault(path.parent, set()).add(path.name)
    for directory, generated in sorted(names.items()):
        if not directory.is_dir() or directory.is_symlink():
            continue
        for entry in sorted(directory.iterdir()):
            m = _TEMP.fullmatch(entry.name)
            if m and m["name"] in generated and entry.is_file() and not entry.is_symlink():
                entry.unlink()
                report.cleaned.append(entry.relative_to(item.folder.parent).as_posix())


def _remove_obsolete(folder: Path, name: str, old: dict[str, str], new: set[str],
                     report: Report) -> None:
    for rel in sorted(set(old) - new - {MANIFEST}):
        try:
            path = safe_file(folder, rel)
        except OutputError:
            continue  # a manifest entry that would escape the folder is never acted upon
        content = _current(path)
        if content is None:
            continue
        if sha256(content) != old[rel]:
            report.kept.append(f"{name}/{rel}")
            continue
        path.unlink()
        report.removed.append(f"{name}/{rel}")
        parent = path.parent
        while parent != folder and not any(parent.iterdir()):
            parent.rmdir()
            parent = parent.parent


def check(out: Path, sets: list[OutputSet]) -> list[Difference]:
    """What `write` would change, as unified diffs (empty when up to date)."""
    found: list[Difference] = []
    for output in sets:
        if output.verified:
            continue
        folder = safe_folder(out, output.folder)
        files = output.with_manifest()
        for rel, content in sorted(files.items()):
            path = safe_file(folder, rel)
            current = _current(path)
            shown = f"{output.folder}/{rel}"
            if current is None:
                found.append(Difference(shown, "missing", f"missing: {shown}\n"))
            elif current != content and (rel != MANIFEST or _without_inputs(current)
                                         != _without_inputs(content)):
                found.append(Difference(shown, "changed", _diff(shown, current, content)))
        old = read_manifest(folder)
        for rel in sorted(set(old) - set(files)):
            try:
                current = _current(safe_file(folder, rel))
            except OutputError:
                continue  # never looked at: write() would not act on it either
            if current is not None and sha256(current) == old[rel]:
                shown = f"{output.folder}/{rel}"
                found.append(Difference(shown, "obsolete", f"obsolete: {shown} "
                                        "(generated before, no longer produced)\n"))
    return found


def _diff(name: str, current: bytes, expected: bytes) -> str:
    try:
        a = current.decode("utf-8").splitlines(keepends=True)
        b = expected.decode("utf-8").splitlines(keepends=True)
    except UnicodeDecodeError:
        return f"binary file differs: {name}\n"
    lines = difflib.unified_diff(a, b, fromfile=f"{name} (on disk)",
                                 tofile=f"{name} (generated)")
    return "".join(line if line.endswith("\n") else line + "\n" for line in lines)
