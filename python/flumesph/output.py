"""Writers for the run directory: atomic text files, the CSV time series and
ParaView-readable particle snapshots (VTK XML PolyData, .vtp, with a .pvd time index)."""
from __future__ import annotations

import base64
import csv
import fcntl
import io
import json
import os
import re
import socket
import sys
import tempfile
import time
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from .errors import OutputError


def write_atomic(path: Path, data: bytes | str) -> None:
    """Writes to a temporary file beside `path`, flushes, then renames: the file is
    either complete or absent, never half-written."""
    path = Path(path)
    raw = data.encode() if isinstance(data, str) else data
    try:
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
        try:
            with os.fdopen(fd, "wb") as f:
                f.write(raw)
                f.flush()
                os.fsync(f.fileno())
            os.chmod(tmp, 0o644)  # mkstemp makes 0600; outputs are for sharing
            os.replace(tmp, path)
        except BaseException:
            if os.path.exists(tmp):
                os.unlink(tmp)
            raise
    except OSError as e:
        raise OutputError(f"cannot write {path}: {e.strerror or e}") from None


def write_netcdf_atomic(path: Path, ds) -> None:
    """An xarray Dataset to NetCDF (netCDF4 engine) through a temporary file, fsync and
    rename, like write_atomic."""
    path = Path(path)
    tmp = path.parent / f".{path.name}.{os.getpid()}.tmp"
    try:
        ds.to_netcdf(tmp, engine="netcdf4")
        with open(tmp, "rb") as f:
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except OSError as e:
        tmp.unlink(missing_ok=True)
        raise OutputError(f"cannot write {path}: {e.strerror or e}") from None
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def write_json(path: Path, obj: Mapping[str, Any]) -> None:
    write_atomic(path, json.dumps(obj, indent=2, allow_nan=False, default=_json_default) + "\n")


def _json_default(o: Any) -> Any:
    if isinstance(o, (np.floating, np.integer)):
        return o.item()
    raise TypeError(f"not JSON serialisable: {type(o)}")


_VTK_TYPES = {np.dtype("float64"): "Float64", np.dtype("float32"): "Float32", np.dtype("int32"): "Int32", np.dtype("uint32"): "UInt32", np.dtype("uint8"): "UInt8", np.dtype("int64"): "Int64"}


def _data_array(name: str, arr: np.ndarray, components: int = 1) -> str:
    arr = np.ascontiguousarray(arr)
    if arr.dtype == np.bool_:
        arr = arr.astype(np.uint8)
    vtk_type = _VTK_TYPES[arr.dtype]
    payload = arr.tobytes()
    header = np.array([len(payload)], dtype=np.uint32).tobytes()
    enc = base64.b64encode(header).decode() + base64.b64encode(payload).decode()
    return f'<DataArray type="{vtk_type}" Name="{name}" NumberOfComponents="{components}" format="binary">{enc}</DataArray>'


def vtp_bytes(particles: Mapping[str, np.ndarray], time: float) -> bytes:
    """VTK XML PolyData of particles as vertices, with every field as point data.
    Units: x, y m; u, v m/s; rho kg/m³; p Pa; mass kg; nu_t m²/s; tau_xy Pa."""
    x, y = particles["x"], particles["y"]
    n = len(x)
    points = np.column_stack([x, y, np.zeros(n)]).astype(np.float64)
    fields = []
    vel = np.column_stack([particles["u"], particles["v"], np.zeros(n)])
    fields.append(_data_array("velocity", vel, 3))
    for name in ("rho", "p", "mass", "nu_t", "tau_xy", "div_r", "id", "is_wall"):
        if name in particles:
            fields.append(_data_array(name, np.asarray(particles[name])))
    conn = np.arange(n, dtype=np.int64)
    offs = np.arange(1, n + 1, dtype=np.int64)
    xml = (
        '<?xml version="1.0"?>\n'
        '<VTKFile type="PolyData" version="1.0" byte_order="LittleEndian" header_type="UInt32">\n'
        "<PolyData>\n"
        f'<FieldData><DataArray type="Float64" Name="TimeValue" NumberOfTuples="1" format="ascii">{time!r}</DataArray></FieldData>\n'
        f'<Piece NumberOfPoints="{n}" NumberOfVerts="{n}" NumberOfLines="0" NumberOfStrips="0" NumberOfPolys="0">\n'
        f'<PointData Vectors="velocity">{"".join(fields)}</PointData>\n'
        f"<Points>{_data_array('Points', points, 3)}</Points>\n"
        f"<Verts>{_data_array('connectivity', conn)}{_data_array('offsets', offs)}</Verts>\n"
        "</Piece>\n</PolyData>\n</VTKFile>\n"
    )
    return xml.encode()


def pvd_text(entries: list[tuple[float, str]]) -> str:
    rows = "\n".join(f'  <DataSet timestep="{t!r}" group="" part="0" file="{f}"/>' for t, f in entries)
    return f'<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n<Collection>\n{rows}\n</Collection>\n</VTKFile>\n'


class TimeSeries:
    """Rows of whole-domain quantities, kept in memory and rewritten atomically."""

    COLUMNS = (
        ("time_s", "time_s"),
        ("steps", "steps"),
        ("dt_s", "dt_s"),
        ("depth_averaged_velocity_ms", "depth_averaged_velocity_ms"),
        ("surface_elevation_m", "surface_elevation_m"),
        ("mean_u_ms", "mean_u_ms"),
        ("kinetic_energy_j_per_m", "kinetic_energy_j_per_m"),
        ("max_speed_ms", "max_speed_ms"),
        ("total_mass_kg", "total_mass_kg"),
        ("min_density_kgm3", "min_rho_kgm3"),
        ("max_density_kgm3", "max_rho_kgm3"),
    )

    def __init__(self) -> None:
        self.rows: list[tuple] = []

    def add(self, diag: Mapping[str, Any]) -> None:
        self.rows.append(tuple(diag[src] for _, src in self.COLUMNS))

    def state_dict(self) -> dict[str, Any]:
        return {"rows": [list(r) for r in self.rows]}

    def load_state_dict(self, state: Mapping[str, Any]) -> None:
        self.rows = [tuple(r) for r in state["rows"]]

    def column(self, name: str) -> np.ndarray:
        i = [c for c, _ in self.COLUMNS].index(name)
        return np.array([r[i] for r in self.rows], dtype=float)

    def csv(self) -> str:
        head = ",".join(c for c, _ in self.COLUMNS)
        lines = [head] + [",".join(repr(v) if isinstance(v, float) else str(v) for v in r) for r in self.rows]
        return "\n".join(lines) + "\n"


PROFILE_COLUMNS = ("y_m", "u_ms", "v_ms", "u_rms_ms", "v_rms_ms", "tau_pa", "nu_t_m2s", "column_u_ms", "u_rms_modelled_ms", "v_rms_modelled_ms")


def profiles_csv(prof: Mapping[str, Any]) -> str:
    """Time-averaged profiles as CSV (unit in each column name); empty cells for NaN."""
    cols = [c for c in PROFILE_COLUMNS if c in prof]
    lines = [",".join(cols)]
    for i in range(len(prof["y_m"])):
        vals = [prof[c][i] for c in cols]
        lines.append(",".join("" if v != v else repr(float(v)) for v in vals))
    return "\n".join(lines) + "\n"


def read_vtp(path: Path) -> dict[str, Any]:
    """Reads a snapshot written by `vtp_bytes`: {"points": (n, 3), "time": float, and each
    point-data array by name}."""
    text = Path(path).read_text()
    types = {"Float64": np.float64, "Float32": np.float32, "Int32": np.int32, "Int64": np.int64, "UInt8": np.uint8, "UInt32": np.uint32}
    out: dict[str, Any] = {}
    for m in re.finditer(r'<DataArray type="(\w+)" Name="(\w+)" NumberOfComponents="(\d+)" format="binary">([^<]*)</DataArray>', text):
        kind, name, nc, enc = m.group(1), m.group(2), int(m.group(3)), m.group(4)
        raw = base64.b64decode(enc[8:])  # after the 4-byte length header (8 base64 chars)
        arr = np.frombuffer(raw, dtype=types[kind])
        out[name.lower() if name == "Points" else name] = arr.reshape(-1, nc) if nc > 1 else arr
    t = re.search(r'Name="TimeValue" NumberOfTuples="1" format="ascii">([^<]*)</DataArray>', text)
    out["time"] = float(t.group(1)) if t else float("nan")
    return out


class RunLock:
    """One run per directory: an advisory lock (flock) on DIR/.flumesph.lock, held while a
    run writes DIR. The kernel drops it when the holding process ends, however it ends, so
    a lock file left behind by a killed run blocks nothing; the file names its last holder
    for the message a second run gets. The lock keeps other processes out; Simulations of
    one process share it (an API user may load a checkpoint of a run it holds)."""

    NAME = ".flumesph.lock"
    _shared: dict[str, list] = {}  # resolved directory -> [open lock file, holders in this process]

    def __init__(self, directory: Path):
        self.directory = Path(directory)
        self._key: str | None = None

    @property
    def held(self) -> bool:
        return self._key is not None

    def acquire(self) -> "RunLock":
        if self._key is not None:
            return self
        key = str(self.directory.resolve())
        if key in self._shared:
            self._shared[key][1] += 1
            self._key = key
            return self
        path = self.directory / self.NAME
        try:
            f = open(path, "a+")
        except OSError as e:
            raise OutputError(f"cannot lock run directory {self.directory}: {e.strerror or e}") from None
        try:
            fcntl.flock(f.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            f.seek(0)
            holder = f.read().strip() or "a process that has not yet written its name"
            f.close()
            raise OutputError(
                f"run directory {self.directory} is in use by another run ({holder}); "
                "wait for it to end or stop it, or choose another --out"
            ) from None
        f.seek(0)
        f.truncate()
        started = time.strftime("%Y-%m-%d %H:%M:%S", time.localtime())
        f.write(f"pid {os.getpid()} on {socket.gethostname()} since {started}: {' '.join(sys.argv)[:200]}\n")
        f.flush()
        self._shared[key] = [f, 1]
        self._key = key
        return self

    def release(self) -> None:
        if self._key is None:
            return
        entry = self._shared[self._key]
        entry[1] -= 1
        if entry[1] == 0:
            entry[0].close()  # closing the only descriptor drops the flock
            del self._shared[self._key]
        self._key = None


def prepare_run_directory(out: Path) -> None:
    """Creates `out` (and its parents) as a directory, or says plainly why it cannot be one."""
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise OutputError(f"--out {out} is an existing file, not a directory; choose a directory for the run")
    for parent in out.parents:
        if parent.exists():
            if not parent.is_dir():
                raise OutputError(f"--out {out} lies under {parent}, which is a file, not a directory")
            break
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise OutputError(f"cannot create run directory {out}: {e.strerror or e}") from None


def read_user_csv(path: str | Path, required: tuple[str, ...], optional: tuple[str, ...], what: str, error: type[Exception]) -> list[tuple[int, dict[str, str]]]:
    """The rows of a CSV a user wrote (a measured profile, reference conditions): lines
    starting with # are comments, the header must hold `required` and may hold `optional`.
    Returns (data line number, {column: stripped text}); `error` (naming the file, the
    columns it lacks or does not know) otherwise."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as e:
        raise error(f"cannot read {what} {path}: {getattr(e, 'strerror', None) or e}") from None
    columns = f"columns: {', '.join(required)}, and optionally {', '.join(optional)} (units in the names)"
    lines = [line for line in text.splitlines() if line.strip() and not line.lstrip().startswith("#")]
    if not lines:
        raise error(f"{path}: no rows; a {what} has the header {','.join(required)}; {columns}")
    reader = csv.DictReader(io.StringIO("\n".join(lines)))
    header = [h.strip() for h in reader.fieldnames or []]
    missing = [c for c in required if c not in header]
    if missing:
        raise error(f"{path}: the header lacks {', '.join(missing)} (it has {', '.join(header) or 'nothing'}); {columns}")
    unknown = [h for h in header if h not in required + optional]
    if unknown:
        raise error(f"{path}: unknown column {unknown[0]}; {columns}")
    return [(i, {(k or "").strip(): (v or "").strip() for k, v in row.items()}) for i, row in enumerate(reader, start=1)]

