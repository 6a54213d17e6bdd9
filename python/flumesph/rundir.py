"""Reading the files of a run directory: each file that is there but cannot be read
(truncated, garbled, empty, not what its name says) is an `OutputError` naming the file
and what is wrong with it, never a traceback from the library that parsed it.

Used by `report`, `report --compare`, the sweep report and validation. Nothing here
writes or deletes a file.
"""
from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from .case import Case
from .errors import CaseError, OutputError
from .output import read_vtp


def damaged(path: Path, what: str, error: BaseException | str) -> OutputError:
    reason = str(error).strip().splitlines()[0] if str(error).strip() else type(error).__name__
    size = path.stat().st_size if path.exists() else 0
    return OutputError(f"{path} cannot be read: {what} ({size} bytes; {reason}). "
                       "Restore it, or move it away to go on without it")


def _whole_text(path: Path) -> None:
    """flumesph ends every text file it writes with a newline: a TOML or CSV file without
    one was cut off, and may still parse (cut at a line's end, it would, with fewer rows
    or fields than were written)."""
    with open(path, "rb") as f:
        f.seek(0, 2)
        size = f.tell()
        if size == 0:
            raise damaged(path, "an empty file", "zero length")
        f.seek(size - 1)
        if f.read(1) != b"\n":
            raise damaged(path, "cut off (truncated): its last line is incomplete", "no newline at the end")


def read_case(directory: Path):
    """DIR/case.toml as a Case."""
    path = Path(directory) / "case.toml"
    if not path.exists():
        raise OutputError(f"{directory} is not a run directory: it has no case.toml")
    _whole_text(path)
    try:
        return Case.from_toml(path)
    except CaseError as e:
        raise damaged(path, "not a valid case file (truncated or edited?)", e) from None
    except (OSError, UnicodeDecodeError, ValueError) as e:
        raise damaged(path, "not a readable TOML file", e) from None


def read_summary(directory: Path) -> dict[str, Any]:
    """DIR/summary.json as a dict."""
    path = Path(directory) / "summary.json"
    if not path.exists():
        raise OutputError(f"{directory} is not a run directory: it has no summary.json")
    try:  # a cut JSON object never parses: no newline check needed
        if path.stat().st_size == 0:
            raise ValueError("zero length")
        summary = json.loads(path.read_bytes().decode("utf-8"))
    except (OSError, UnicodeDecodeError, ValueError) as e:
        raise damaged(path, "not a whole JSON file", e) from None
    if not isinstance(summary, dict):
        raise damaged(path, "not a JSON object of the run's numbers", f"a {type(summary).__name__}")
    return summary


def read_csv(directory: Path, name: str, columns: tuple[str, ...] = (), text_columns: tuple[str, ...] | None = ()):
    """DIR/NAME as a pandas DataFrame, or None if the file is absent. `columns` must be
    there; columns other than `text_columns` must hold numbers (None: any may hold text)."""
    import pandas as pd

    path = Path(directory) / name
    if not path.exists():
        return None
    _whole_text(path)
    try:
        df = pd.read_csv(path)
    except (OSError, UnicodeDecodeError, ValueError, pd.errors.ParserError, pd.errors.EmptyDataError) as e:
        raise damaged(path, "not a readable CSV table", e) from None
    missing = [c for c in columns if c not in df.columns]
    if missing:
        raise damaged(path, f"a table without the column(s) {', '.join(missing)}", f"it has {', '.join(map(str, df.columns[:8])) or 'none'}")
    text = df.select_dtypes(exclude="number").columns.tolist()
    if text and text_columns is not None and not set(text) <= set(text_columns):
        odd = sorted(set(text) - set(text_columns))
        raise damaged(path, "a table with text where numbers belong (garbled?)", f"column {odd[0]}")
    return df


def read_netcdf(directory: Path, name: str):
    """DIR/NAME loaded into memory as an xarray Dataset (the file closed), or None if absent."""
    import xarray as xr

    path = Path(directory) / name
    if not path.exists():
        return None
    if path.stat().st_size == 0:
        raise damaged(path, "an empty file", "zero length")
    try:
        return xr.load_dataset(path)
    except Exception as e:  # noqa: BLE001 - the NetCDF/HDF5 backends raise many kinds on a damaged file
        raise damaged(path, "not a readable NetCDF file (truncated or garbled?)", e) from None


def read_snapshot(path: Path) -> dict[str, Any]:
    """A particle snapshot (snapshots/particles_*.vtp) as `output.read_vtp` reads it; every
    array the same length as the points."""
    path = Path(path)
    if path.stat().st_size == 0:
        raise damaged(path, "an empty file", "zero length")
    try:
        snap = read_vtp(path)
    except (OSError, UnicodeDecodeError, ValueError, KeyError) as e:
        raise damaged(path, "not a readable VTK particle file", e) from None
    n = len(snap.get("points", ()))
    short = [k for k, v in snap.items() if k != "time" and len(v) != n]
    if n == 0 or short:
        raise damaged(path, "a particle file cut off or garbled", f"{n} points" + (f", {short[0]} of another length" if short else ""))
    return snap
