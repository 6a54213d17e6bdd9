"""`flumesph calibrate [REFERENCE.csv]`: the one global drag constant (bed.unit_width b, or
bed.drag_coefficient C_d; the drag sees only C_d/b) that makes the worst error in U of the
column model over a set of measured conditions least, with the floor the data allow.

The reference is Table 1 by default, or a CSV with one row per measured condition:

    name,water_depth_m,bed_slope,mean_velocity_ms,sphere_diameter_m,roughness_height_m
    run-a,0.040,0.004,0.28,0.025,0.010

(`name` and `datum_below_top_m`, the measurement datum below the sphere tops, default
0.004 m as in the paper, are optional; lines starting with # are comments). Each row is a
condition preset with that depth, slope and bed, so the column model is the one the
conditions run against.

The floor: rows with the same h_w, D and h_d differ only in slope, so any model whose
resistance depends on depth and bed alone gives U ∝ √S₀ between them; when the measured ratio
U_i/U_j differs from √(S_i/S_j) by the factor r, no such model gets both within
|r − 1|/(r + 1) (the errors that split the factor evenly).
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .case import Case
from .column import ColumnParameters, solve_many
from .errors import CaseError
from .output import read_user_csv

PARAMETERS = {"unit_width": ("bed.unit_width", "m"), "drag_coefficient": ("bed.drag_coefficient", "-")}
COLUMNS = ("water_depth_m", "bed_slope", "mean_velocity_ms", "sphere_diameter_m", "roughness_height_m")


@dataclass(frozen=True)
class Reference:
    name: str
    water_depth_m: float
    bed_slope: float
    mean_velocity_ms: float
    sphere_diameter_m: float
    roughness_height_m: float
    datum_below_top_m: float = 0.004

    def case(self):
        depth = self.water_depth_m + self.roughness_height_m - self.datum_below_top_m
        return Case.preset("condition-1").with_overrides({
            "name": self.name, "domain.depth": round(depth, 12), "domain.slope": self.bed_slope,
            "bed.sphere_diameter": self.sphere_diameter_m, "bed.roughness_height": self.roughness_height_m,
            "bed.datum_below_top": self.datum_below_top_m, "reference.mean_velocity": self.mean_velocity_ms,
        })


def table1() -> list[Reference]:
    """The paper's 8 conditions, as the condition presets lay them out."""
    out = []
    for n in range(1, 9):
        c = Case.preset(f"condition-{n}")
        h_w = c["domain.depth"] - c.datum
        out.append(Reference(f"condition-{n}", h_w, c["domain.slope"], c["reference.mean_velocity"], c["bed.sphere_diameter"], c["bed.roughness_height"], c["bed.datum_below_top"]))
    return out


def read_reference(path: str | Path) -> list[Reference]:
    """The rows of a reference CSV (see the module docs); CaseError naming the line, the
    column and the value otherwise."""
    path = Path(path)
    rows = read_user_csv(path, COLUMNS, ("name", "datum_below_top_m"), "reference file", CaseError)
    out = []
    for line, row in rows:
        values = {}
        for c in COLUMNS + (("datum_below_top_m",) if row.get("datum_below_top_m") else ()):
            try:
                values[c] = float(row[c])
            except (TypeError, ValueError):
                raise CaseError(f"{path}: data line {line}: {c} ({row.get(c)!r}) is not a number") from None
            if not math.isfinite(values[c]) or values[c] <= 0:
                raise CaseError(f"{path}: data line {line}: {c} ({row[c]}) must be a positive number")
        ref = Reference(row.get("name") or f"row-{line}", **values)
        if ref.roughness_height_m > ref.sphere_diameter_m:
            raise CaseError(f"{path}: {ref.name}: roughness_height_m ({ref.roughness_height_m:g}) must not exceed sphere_diameter_m ({ref.sphere_diameter_m:g})")
        try:
            ref.case().to_dict()
        except CaseError as e:
            raise CaseError(f"{path}: {ref.name}: {e}") from None
        out.append(ref)
    if not out:
        raise CaseError(f"{path}: a header and no data lines; give one line per measured condition")
    return out


def floor(refs: list[Reference]) -> tuple[float, list[tuple[str, str, float]]]:
    """(floor %, [(name i, name j, floor % of the pair)]) over the pairs of rows at the same
    h_w, D and h_d (module docs)."""
    pairs = []
    for a in range(len(refs)):
        for b in range(a + 1, len(refs)):
            i, j = refs[a], refs[b]
            same = all(math.isclose(getattr(i, f), getattr(j, f), rel_tol=1e-9) for f in ("water_depth_m", "sphere_diameter_m", "roughness_height_m", "datum_below_top_m"))
            if same:
                r = (i.mean_velocity_ms / j.mean_velocity_ms) / math.sqrt(i.bed_slope / j.bed_slope)
                pairs.append((i.name, j.name, 100.0 * abs(r - 1.0) / (r + 1.0)))
    return (max((p[2] for p in pairs), default=0.0), pairs)


def calibrate(refs: list[Reference], parameter: str = "unit_width") -> dict[str, Any]:
    """The value of `parameter` (a key of PARAMETERS) that makes the worst column-model error
    in U over `refs` least, as a dict (see `flumesph calibrate --json`)."""
    from scipy.optimize import brentq

    if parameter not in PARAMETERS:
        raise CaseError(f'--parameter "{parameter}" must be one of {", ".join(PARAMETERS)}')
    key, unit = PARAMETERS[parameter]
    base = [ColumnParameters.from_case(r.case()) for r in refs]
    measured = np.array([r.mean_velocity_ms for r in refs])
    cd, b = base[0].drag_coefficient, base[0].unit_width

    def errors(q: float) -> np.ndarray:  # q = C_d / b, 1/m
        u = [s.depth_averaged_velocity_ms for s in solve_many([dataclasses.replace(p, drag_coefficient=q * p.unit_width) for p in base])]
        return 100.0 * (np.array(u) / measured - 1.0)

    # every error falls as the drag grows, so the worst |error| is least where the largest
    # error and the most negative one are equal and opposite
    def balance(log_q: float) -> float:
        e = errors(math.exp(log_q))
        return float(e.max() + e.min())

    lo, hi = math.log(cd / b) - 0.5, math.log(cd / b) + 0.5
    for _ in range(20):
        if balance(lo) > 0:
            break
        lo -= 0.5
    for _ in range(20):
        if balance(hi) < 0:
            break
        hi += 0.5
    q = math.exp(brentq(balance, lo, hi, xtol=1e-5))  # C_d/b to 0.001 %
    e = errors(q)
    value = cd / q if parameter == "unit_width" else q * b
    worst = float(np.abs(e).max())
    least, pairs = floor(refs)
    return {
        "parameter": key,
        "value": value,
        "unit": unit,
        "fixed": {"bed.drag_coefficient": cd} if parameter == "unit_width" else {"bed.unit_width": b},
        "drag_over_width_per_m": q,
        "errors_pct": {r.name: float(x) for r, x in zip(refs, e)},
        "worst_error_pct": worst,
        "worst": [refs[int(np.argmax(e))].name, refs[int(np.argmin(e))].name],
        "floor_pct": least,
        "floor_pairs": [{"conditions": [a, b_], "floor_pct": f} for a, b_, f in pairs],
    }


def text(result: dict[str, Any], refs: list[Reference]) -> str:
    lines = [f"{result['parameter']} = {result['value']:.4g} {result['unit']}  (" + ", ".join(f"{k} = {v:g}" for k, v in result["fixed"].items()) + f" fixed; the drag sees C_d/b = {result['drag_over_width_per_m']:.4g} 1/m)", "", "condition  U measured, m/s  U column, m/s  error"]
    for r in refs:
        e = result["errors_pct"][r.name]
        lines.append(f"{r.name:<10} {r.mean_velocity_ms:>14.4g} {r.mean_velocity_ms * (1 + e / 100):>14.4f} {e:+7.2f} %")
    lines.append(f"\nworst |error| {result['worst_error_pct']:.2f} % ({result['worst'][0]} high, {result['worst'][1]} low)")
    if result["floor_pairs"]:
        worst_pair = max(result["floor_pairs"], key=lambda p: p["floor_pct"])
        lines.append(f"floor {result['floor_pct']:.2f} %: {worst_pair['conditions'][0]} and {worst_pair['conditions'][1]} share h_w, D and h_d, so a model of depth and bed alone has U ∝ √S₀ between them")
    else:
        lines.append("floor: no two conditions share h_w, D and h_d, so the data set none")
    return "\n".join(lines)
