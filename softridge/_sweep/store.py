"""Where a sweep's rows go: a CSV (or Parquet) file that holds every finished point, at once.

CSV: a commented header (``# key: value`` lines: the package version, the sweep definition as one JSON
line, the units), the column names, then one line per point, appended as soon as the point is done with
a single ``write`` on an ``O_APPEND`` descriptor while SIGINT/SIGTERM are held back, and fsync'ed at least
every :data:`FSYNC_INTERVAL` seconds and at the end.  A killed process therefore leaves whole lines only;
should the machine itself go down mid-write, the torn last line is dropped when the file is read or
resumed.  The header is written to a temporary file and renamed into place.

Parquet (a name ending in ``.parquet``, needs pyarrow): the definition and version go into the schema
metadata; the file is rewritten (temporary file, then rename) after a finished point when
:data:`PARQUET_INTERVAL` seconds have passed since the last write, and at the end or on an interruption:
a hard kill (SIGKILL) can lose the points of that last interval, which ``resume`` computes again.

Resume: the existing file's definition must equal the new one (else refused unless ``force``); its rows
are kept and only the missing points run.
"""

from __future__ import annotations

import contextlib
import csv
import io
import json
import os
import signal
import time
from pathlib import Path

__all__ = ["open_store", "read_sweep", "csv_header", "csv_line", "FSYNC_INTERVAL", "PARQUET_INTERVAL"]

FSYNC_INTERVAL = 0.25
PARQUET_INTERVAL = 1.0
MAGIC = "# softridge sweep"


def _version() -> str:
    """The installed softridge distribution's version (what wrote the file)."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("softridge")
    except PackageNotFoundError:
        return "unknown"


@contextlib.contextmanager
def _signals_held():
    """Hold SIGINT/SIGTERM back (they are delivered at the end) so a row is never half written."""
    block = getattr(signal, "pthread_sigmask", None)
    if block is None:
        yield
        return
    old = block(signal.SIG_BLOCK, {signal.SIGINT, signal.SIGTERM})
    try:
        yield
    finally:
        block(signal.SIG_SETMASK, old)


def _write_all(fd: int, data: bytes) -> None:
    view = memoryview(data)
    while view:
        view = view[os.write(fd, view):]


def _atomic_write(path: Path, data: bytes) -> None:
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    try:
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
        try:
            _write_all(fd, data)
            os.fsync(fd)
        finally:
            os.close(fd)
        os.replace(tmp, path)
    finally:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)


def _parse(column: str, text: str):
    if text == "":
        return None
    if column == "index":
        return int(text)
    if column.endswith("_error"):
        return text
    return float(text)


def _format(value) -> str:
    if value is None:
        return ""
    if isinstance(value, float):
        return repr(value)
    return str(value)


# ---- CSV ---------------------------------------------------------------------------------------------
def csv_header(plan) -> str:
    """The commented header and the column line of a sweep CSV."""
    units = plan.units()
    described = "; ".join(f"{c} [{u}]" for c, u in units.items() if u)
    lines = [
        MAGIC,
        f"# version: {_version()}",
        f"# definition: {json.dumps(plan.definition, sort_keys=True)}",
        f"# units: {described}; *_error: why that model gave no value at the point (empty when it did)",
    ]
    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerow(plan.columns)
    return "\n".join(lines) + "\n" + buf.getvalue()


def csv_line(columns, row: dict) -> str:
    """One row of a sweep CSV (floats with repr: they read back exactly; None is an empty field)."""
    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerow([_format(row.get(c)) for c in columns])
    return buf.getvalue()


def _read_csv(path: Path, *, repair: bool = False):
    """(meta, columns, rows) of a sweep CSV; a torn last line is ignored (and cut off if ``repair``)."""
    data = path.read_bytes()
    end = data.rfind(b"\n") + 1
    if repair and end != len(data):
        with open(path, "r+b") as fh:
            fh.truncate(end)
    text = data[:end].decode("utf-8")
    lines = text.splitlines()
    if not lines or lines[0] != MAGIC:
        raise ValueError(f"{path} is not a softridge sweep file (no '{MAGIC}' header)")
    meta = {}
    n = 0
    while n < len(lines) and lines[n].startswith("#"):
        key, sep, value = lines[n][1:].partition(":")
        if sep:
            meta[key.strip()] = value.strip()
        n += 1
    if "definition" not in meta or n >= len(lines):
        raise ValueError(f"{path}: incomplete sweep header")
    try:
        meta["definition"] = json.loads(meta["definition"])
    except ValueError:
        raise ValueError(f"{path}: the sweep definition in the header is not valid JSON") from None
    reader = csv.reader(lines[n:])
    columns = next(reader)
    rows, seen = [], set()
    for lineno, fields in enumerate(reader, start=n + 2):
        if len(fields) != len(columns):
            raise ValueError(f"{path}: line {lineno} has {len(fields)} fields, expected {len(columns)}")
        row = {c: _parse(c, f) for c, f in zip(columns, fields)}
        if row["index"] in seen:  # cannot happen with this writer; keep the first
            continue
        seen.add(row["index"])
        rows.append(row)
    return meta, columns, rows


class CsvStore:
    """Append-only CSV of a sweep (module docstring)."""

    def __init__(self, path: Path, plan, rows):
        self.path, self.columns, self.rows = path, plan.columns, rows
        self._fd = os.open(path, os.O_WRONLY | os.O_APPEND)
        self._synced = time.monotonic()

    @classmethod
    def create(cls, path: Path, plan):
        _atomic_write(path, csv_header(plan).encode("utf-8"))
        return cls(path, plan, [])

    @classmethod
    def resume(cls, path: Path, plan):
        meta, columns, rows = _read_csv(path, repair=True)
        if columns != plan.columns:
            raise ValueError(f"{path}: columns differ from this sweep's")
        return cls(path, plan, rows)

    def append(self, row: dict) -> None:
        data = csv_line(self.columns, row).encode("utf-8")
        with _signals_held():
            _write_all(self._fd, data)
            now = time.monotonic()
            if now - self._synced >= FSYNC_INTERVAL:
                os.fsync(self._fd)
                self._synced = now

    def close(self) -> None:
        if self._fd is not None:
            with _signals_held():
                os.fsync(self._fd)
                os.close(self._fd)
            self._fd = None


# ---- Parquet -----------------------------------------------------------------------------------------
def _pyarrow(path: Path):
    try:
        import pyarrow
        import pyarrow.parquet
    except ImportError:
        raise ValueError(f"{path}: writing Parquet needs pyarrow (pip install pyarrow); "
                         f"or give a .csv file name") from None
    return pyarrow


def _read_parquet(path: Path):
    pa = _pyarrow(path)
    try:
        table = pa.parquet.read_table(path)
    except (OSError, pa.ArrowException) as exc:
        raise ValueError(f"{path} is not a readable Parquet file: {' '.join(str(exc).split())}") from None
    meta = {k.decode(): v.decode() for k, v in (table.schema.metadata or {}).items()}
    if "softridge.definition" not in meta:
        raise ValueError(f"{path} is not a softridge sweep file (no sweep definition in its metadata)")
    out = {"definition": json.loads(meta["softridge.definition"]), "version": meta.get("softridge.version")}
    return out, table.column_names, table.to_pylist()


class ParquetStore:
    """Parquet file of a sweep, rewritten atomically (module docstring)."""

    def __init__(self, path: Path, plan, rows):
        self.pa = _pyarrow(path)
        self.path, self.plan, self.columns, self.rows = path, plan, plan.columns, list(rows)
        self._written = len(self.rows)
        self._last = time.monotonic()

    @classmethod
    def create(cls, path: Path, plan):
        store = cls(path, plan, [])
        store._write()
        return store

    @classmethod
    def resume(cls, path: Path, plan):
        _, columns, rows = _read_parquet(path)
        if columns != plan.columns:
            raise ValueError(f"{path}: columns differ from this sweep's")
        return cls(path, plan, rows)

    def _schema(self):
        pa = self.pa
        types = {"index": pa.int64()}
        for c in self.columns[1:]:
            types[c] = pa.string() if c.endswith("_error") else pa.float64()
        meta = {"softridge.definition": json.dumps(self.plan.definition, sort_keys=True),
                "softridge.version": _version(),
                "softridge.units": json.dumps(self.plan.units())}
        return pa.schema([pa.field(c, types[c]) for c in self.columns], metadata=meta)

    def _write(self) -> None:
        table = self.pa.Table.from_pylist([{c: r.get(c) for c in self.columns} for r in self.rows],
                                          schema=self._schema())
        buf = self.pa.BufferOutputStream()
        self.pa.parquet.write_table(table, buf)
        with _signals_held():
            _atomic_write(self.path, buf.getvalue().to_pybytes())
        self._written, self._last = len(self.rows), time.monotonic()

    def append(self, row: dict) -> None:
        self.rows.append(row)
        if time.monotonic() - self._last >= PARQUET_INTERVAL:
            self._write()

    def close(self) -> None:
        if self._written != len(self.rows):
            self._write()


# ---- opening -----------------------------------------------------------------------------------------
def _is_parquet(path: Path) -> bool:
    return path.name.lower().endswith(".parquet")


def read_sweep(path) -> tuple[dict, list[dict]]:
    """(meta, rows) of a sweep file (CSV or Parquet): ``meta["definition"]`` is the sweep definition,
    ``meta["version"]`` the softridge version that wrote it; rows as the sweep yielded them (SI, None where a
    model gave no value), in the order they finished."""
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"sweep file not found: {path}")
    meta, _, rows = (_read_parquet if _is_parquet(path) else _read_csv)(path)
    return meta, rows


def open_store(path, plan, *, resume: bool = False, force: bool = False):
    """A store for ``plan`` at ``path``: new, or (``resume``) continued; see the module docstring.

    An existing file is never overwritten silently: without ``resume`` it is refused unless ``force``; with
    ``resume`` its definition must equal ``plan.definition`` (else refused unless ``force``, which starts over).
    """
    path = Path(path)
    kind = ParquetStore if _is_parquet(path) else CsvStore
    if kind is ParquetStore:
        _pyarrow(path)
    if not path.parent.is_dir():
        raise ValueError(f"output directory {path.parent} does not exist")
    if path.exists() and not force:
        if not resume:
            raise ValueError(f"{path} exists: resume to complete it, or force to overwrite it")
        meta, _, _ = (_read_parquet if kind is ParquetStore else _read_csv)(path)
        if meta["definition"] != plan.definition:
            raise ValueError(f"{path} holds a different sweep ({_difference(meta['definition'], plan.definition)}); "
                             f"force to overwrite it")
        return kind.resume(path, plan)
    return kind.create(path, plan)


def _difference(old: dict, new: dict) -> str:
    keys = [k for k in sorted(set(old) | set(new)) if old.get(k) != new.get(k)]
    return "its " + ", ".join(keys) + " differ" if keys else "different definition"
