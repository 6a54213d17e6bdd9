"""The `Case`: a fully validated description of one simulation.

A case is built from defaults (schema.py), a preset or TOML file, and overrides. Every
field is checked before anything runs: a bad value raises `CaseError` naming the field,
the value and what is allowed; an unknown key is rejected with the closest valid name.
"""
from __future__ import annotations

import copy
import difflib
import math
import reprlib
import tomllib
from pathlib import Path
from typing import Any, Mapping

import tomli_w

from . import _core
from .column import end_time, solve_case
from .errors import CaseError
from .presets import PRESETS
from .schema import BY_KEY, Field, FIELDS, LOW_DISSIPATION, RESOLVED_BED, ROUGH_BED, ROUGH_BED_MIN_SOUND_SPEED, SECTIONS, VALIDATED


# A case file is a few kB; a larger one is refused before it is parsed.
MAX_CASE_BYTES = 1 << 20
_UTF16_32_BOMS = {b"\xff\xfe\x00\x00": "UTF-32", b"\x00\x00\xfe\xff": "UTF-32", b"\xff\xfe": "UTF-16", b"\xfe\xff": "UTF-16"}


def _flatten(data: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    flat: dict[str, Any] = {}
    for k, v in data.items():
        key = f"{prefix}{k}"
        if key in SECTIONS:
            if not isinstance(v, Mapping):
                fields = [f.key for f in FIELDS if f.key.startswith(key + ".")][:2]
                example = ", ".join(f.rsplit(".", 1)[1] for f in fields)
                raise CaseError(f"{key} ({_fmt(v)}) is a section, not a value: must be a table [{key}] of fields such as {example}")
            flat.update(_flatten(v, key + "."))
        else:
            flat[key] = v
    return flat


def decode_case_bytes(raw: bytes, source: str) -> str:
    """The text of a case file: UTF-8 (a UTF-8 byte-order mark is dropped); anything else
    is a CaseError that says what the bytes are."""
    if len(raw) > MAX_CASE_BYTES:
        raise CaseError(f"{source}: {len(raw)} bytes is too large for a case file (at most {MAX_CASE_BYTES} bytes)")
    for bom, name in _UTF16_32_BOMS.items():
        if raw.startswith(bom):
            raise CaseError(f"{source}: is {name} text (it starts with a {name} byte-order mark); save the case file as UTF-8")
    if raw.startswith(b"\xef\xbb\xbf"):
        raw = raw[3:]
    nul = raw.find(b"\x00")
    if nul >= 0:
        raise CaseError(f"{source}: holds a NUL byte (byte {nul}), so it is a binary file, not a TOML case file")
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as e:
        raise CaseError(f"{source}: is not UTF-8 text (byte {e.start} is 0x{raw[e.start]:02x}); a TOML case file must be UTF-8") from None


def _nest(flat: Mapping[str, Any]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, v in flat.items():
        parts = key.split(".")
        d = out
        for p in parts[:-1]:
            d = d.setdefault(p, {})
        d[parts[-1]] = v
    return out


def _suggest(key: str) -> str:
    names = [f.key for f in FIELDS] + list(SECTIONS)
    close = difflib.get_close_matches(key, names, n=1, cutoff=0.5)
    if not close and "." in key:
        leaf = key.rsplit(".", 1)[1]
        leaves = {f.key.rsplit(".", 1)[-1]: f.key for f in FIELDS}
        hit = difflib.get_close_matches(leaf, list(leaves), n=1, cutoff=0.6)
        close = [leaves[hit[0]]] if hit else []
    return f'; did you mean "{close[0]}"?' if close and close[0] != key else ""


_short = reprlib.Repr()
_short.maxlevel, _short.maxlist, _short.maxdict, _short.maxstring, _short.maxother, _short.maxlong = 3, 4, 4, 40, 40, 40


def _fmt(value: Any, unit: str = "") -> str:
    """A value as an error message shows it: strings in quotes, numbers with their unit,
    long or deeply nested values cut short."""
    if isinstance(value, str):
        return f'"{value}"' if len(value) <= 40 else f'"{value[:37]}..."'
    text = _short.repr(value)
    return f"{text} {unit}" if unit and unit != "-" and _is_number(value) else text


def _is_number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _is_finite(v: Any) -> bool:
    """A number that is finite as a float (an integer beyond 1.8e308 is not)."""
    if not _is_number(v):
        return False
    try:
        return math.isfinite(v)
    except OverflowError:
        return False


def _check_field(f: Field, value: Any) -> Any:
    """Returns the normalised value or raises CaseError."""
    def bad(why: str | None = None) -> CaseError:
        return CaseError(f"{f.key} ({_fmt(value, f.unit)}) {why or 'is not allowed'}: must be {f.allowed()}")

    if isinstance(value, Mapping) and f.kind != "blocks":
        raise bad("is a table, not a value")
    if f.kind == "str":
        if not isinstance(value, str):
            raise bad("is not a string")
        return value
    if f.kind == "bool":
        if not isinstance(value, bool):
            raise bad("is not a boolean")
        return value
    if f.kind == "choice":
        if value not in f.choices:
            raise bad()
        return value
    if f.kind == "float-or-choice" and isinstance(value, str):
        if value not in f.choices:
            raise bad()
        return value
    if f.kind in ("float", "int", "float-or-choice"):
        if not _is_number(value):
            raise bad("is not a number")
        if not _is_finite(value):
            raise bad("is not finite")
        if f.kind == "int":
            if isinstance(value, float) and not value.is_integer():
                raise bad("is not an integer")
            value = int(value)
        else:
            value = float(value)
        if f.low is not None and (value < f.low or (f.low_open and value == f.low)):
            raise bad("is out of range")
        if f.high is not None and (value > f.high or (f.high_open and value == f.high)):
            raise bad("is out of range")
        return value
    if f.kind == "floats":
        if not isinstance(value, list) or not all(_is_finite(v) for v in value):
            raise bad("is not a list of finite numbers")
        return [float(v) for v in value]
    if f.kind == "blocks":
        if not isinstance(value, list):
            raise bad("is not a list")
        blocks = []
        for i, b in enumerate(value):
            ok = isinstance(b, Mapping) and set(b) == {"x", "y"} and all(
                isinstance(b[c], list) and len(b[c]) == 2 and all(_is_finite(t) for t in b[c]) for c in ("x", "y")
            )
            if not ok:
                raise CaseError(f"{f.key}[{i}] ({_fmt(b)}) must be {{ x = [x0, x1], y = [y0, y1] }} in m")
            x0, x1 = (float(t) for t in b["x"])
            y0, y1 = (float(t) for t in b["y"])
            if not (x1 > x0 and y1 > y0):
                raise CaseError(f"{f.key}[{i}] (x = [{x0}, {x1}], y = [{y0}, {y1}] m) must have x1 > x0 and y1 > y0")
            blocks.append({"x": [x0, x1], "y": [y0, y1]})
        return blocks
    raise AssertionError(f"unknown field kind {f.kind}")


def _sphere_bed(kind: str, drag: bool, model: str) -> bool:
    """A flume with a bed of spheres, as a drag term, resolved or hybrid (`Case.sphere_bed`)."""
    return kind == "flume" and (bool(drag) or model in ("resolved", "hybrid"))


def _preset_name(name: Any, what: str) -> str:
    """`name` if it is a built-in case, else a CaseError with the nearest name."""
    if isinstance(name, str) and name in PRESETS:
        return name
    close = difflib.get_close_matches(name, list(PRESETS), n=1) if isinstance(name, str) else []
    hint = f'; did you mean "{close[0]}"?' if close else ""
    prefix = f'unknown {what} "{name}"' if isinstance(name, str) else f"{what} ({_fmt(name)}) must be the name of a preset"
    raise CaseError(f"{prefix}{hint} (see `flumesph presets`)")


def _background_pressure(v: Mapping[str, Any], scheme: str) -> float:
    """fluid.background_pressure = "auto": ρ₀U² in a box under the validated and sphysics
    schemes (twice the least that keeps the Taylor-Green vortex's pressure positive), 0
    elsewhere and under low-dissipation (schema.py)."""
    if v["domain.kind"] != "box" or scheme == "low-dissipation":
        return 0.0
    u = v["initial.speed"] if v["initial.velocity"] == "taylor-green" else (abs(v["initial.velocity"]) if isinstance(v["initial.velocity"], float) else 0.0)
    return float(v["fluid.density"] * u * u)


class Case:
    """A validated case. Build with `Case.preset`, `Case.from_toml` or `Case.from_dict`."""

    def __init__(self, data: Mapping[str, Any] | None = None, *, preset: str | None = None):
        """`data`: the fields given (nested by section or dotted); `preset`: the name of the
        built-in case they sit on (also `base` in `data`). Each field resolves to the first of:
        `data`; the preset's values; the scheme's recipe for a rough-bed flume
        (schema.ROUGH_BED, with c₀ and the paper's start from the column model); the scheme's
        defaults for the domain kind (schema.VALIDATED); the schema default."""
        if data is not None and not isinstance(data, Mapping):
            raise CaseError(f"a case ({_fmt(data)}) must be a table of sections and fields, such as {{'domain': {{'depth': 0.046}}}}")
        given = _flatten(data or {})
        if "base" in given:  # `base = "condition-3"` at the top of a case file: the preset it starts from
            base_name = given.pop("base")
            if preset is not None and base_name != preset:
                raise CaseError(f'base ("{base_name}") names another preset than the one this case starts from ("{preset}")')
            preset = _preset_name(base_name, "base")
        unknown = [k for k in given if k not in BY_KEY]
        if unknown:
            k = unknown[0]
            raise CaseError(f'unknown case key "{k}"{_suggest(k)}')
        layers: list[dict[str, Any]] = []
        base: dict[str, Any] = {}
        if preset is not None:
            base = _flatten(PRESETS[preset].data)
        pick = lambda key: given.get(key, base.get(key, BY_KEY[key].default))  # noqa: E731
        scheme = _check_field(BY_KEY["numerics.scheme"], pick("numerics.scheme"))
        kind = _check_field(BY_KEY["domain.kind"], pick("domain.kind"))
        rough = _sphere_bed(kind, _check_field(BY_KEY["bed.drag"], pick("bed.drag")), _check_field(BY_KEY["bed.model"], pick("bed.model")))
        if scheme == "validated":
            layers.append(VALIDATED[kind])
        elif scheme == "low-dissipation":
            layers.append(LOW_DISSIPATION[kind])
        if rough:
            layers.append(ROUGH_BED[scheme])
        layers += [base, given]
        explicit = {**base, **given}
        values = {f.key: copy.deepcopy(f.default) for f in FIELDS}
        for layer in layers:
            for k, v in layer.items():
                values[k] = _check_field(BY_KEY[k], v)
        if values["bed.model"] in ("resolved", "hybrid"):
            for k, v in RESOLVED_BED.items():
                if k not in given:
                    values[k] = v
        if values["fluid.background_pressure"] == "auto":
            values["fluid.background_pressure"] = _background_pressure(values, scheme)
        self._values = values
        self._preset = preset
        self._given = given
        self.notes: list[str] = []
        self.warnings: list[str] = []
        self._solver_config: dict[str, Any] | None = None
        self._check_rules()
        if rough:
            self._rough_bed_protocol(scheme, explicit)
        self._check_speeds()

    # construction -------------------------------------------------------------------
    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> "Case":
        return cls(data)

    @classmethod
    def from_toml(cls, path: str | Path) -> "Case":
        path = Path(path)
        try:
            with open(path, "rb") as f:
                raw = f.read(MAX_CASE_BYTES + 1)
        except OSError as e:
            raise CaseError(f"cannot read case file {path}: {e.strerror}") from None
        return cls.from_toml_string(decode_case_bytes(raw, str(path)), source=str(path))

    @classmethod
    def from_toml_string(cls, text: str, source: str = "<string>") -> "Case":
        if len(text) > MAX_CASE_BYTES:
            raise CaseError(f"{source}: {len(text)} characters is too large for a case file (at most {MAX_CASE_BYTES})")
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as e:
            raise CaseError(f"{source}: malformed TOML: {e}") from None
        except RecursionError:
            raise CaseError(f"{source}: arrays or tables nested too deeply for a case file") from None
        return cls(data)

    @classmethod
    def preset(cls, name: str) -> "Case":
        return cls(preset=_preset_name(name, "preset"))

    @classmethod
    def load(cls, spec: str) -> "Case":
        """A preset name or a path to a TOML file."""
        if spec in PRESETS:
            return cls.preset(spec)
        if spec.endswith(".toml") or Path(spec).exists():
            return cls.from_toml(spec)
        return cls.preset(spec)

    def with_overrides(self, overrides: Mapping[str, Any]) -> "Case":
        """A new case with dotted keys replaced (the same keys as `--set`). The fields that
        were not given keep following the preset and the scheme, so
        `Case.preset("condition-3").with_overrides({"numerics.scheme": "sphysics"})` is the
        paper's condition 3."""
        given = dict(self._given)
        for k, v in overrides.items():
            if k not in BY_KEY and k not in SECTIONS:
                raise CaseError(f'unknown case key "{k}"{_suggest(k)}')
            given[k] = v
        return Case(given, preset=self._preset)

    # access -------------------------------------------------------------------------
    def __getitem__(self, key: str) -> Any:
        return self._values[key]

    def get(self, key: str) -> Any:
        return self._values[key]

    @property
    def name(self) -> str:
        return self._values["name"]

    def to_dict(self) -> dict[str, Any]:
        """Fully resolved case, nested by section, SI units."""
        return _nest(copy.deepcopy(self._values))

    def to_toml(self) -> str:
        return tomli_w.dumps(self.to_dict())

    def __repr__(self) -> str:
        return f"Case({self.name!r})"

    def changed_fields(self, other: "Case") -> list[str]:
        """The dotted keys whose values differ between this case and `other`, sorted."""
        return sorted(k for k in self._values if self._values[k] != other._values[k])

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Case) and other._values == self._values

    # derived quantities ---------------------------------------------------------------
    @property
    def h(self) -> float:
        """The smoothing length, m, as the core derives it."""
        return self.solver_config()["h"]

    @property
    def row_spacing(self) -> float:
        """Δy, m: the vertical spacing of the laid-out fluid rows. A flume's depth and a
        channel's height are laid out exactly, as round(H/Δx) rows H/round(H/Δx) apart; a
        tank's and a box's rows are Δx apart."""
        dx, kind = self["numerics.dx"], self["domain.kind"]
        if kind in ("tank", "box"):
            return dx
        H = self["domain.depth"] if kind == "flume" else self["domain.height"]
        return H / max(1, round(H / dx))

    def gravity_vector(self) -> tuple[float, float]:
        """g (sin θ, −cos θ), tan θ = S₀ (exact tilt, not the small-slope g(S₀, −1)), m/s², as
        the core derives it."""
        gx, gy = self.solver_config()["gravity"]
        return gx, gy

    def solver_config(self) -> dict[str, Any]:
        """The core's solver configuration of this case (crates/flumesph-core/src/case.rs
        derives it; computed once per case): h, gravity, sps_delta, …."""
        if self._solver_config is None:
            self._solver_config = _core.solver_config(self.to_dict())
        return self._solver_config

    @property
    def datum(self) -> float:
        """y₀, m: the level above which water depth and depth-averaged velocity are
        measured (h_d − bed.datum_below_top over a sphere bed, the flume bed otherwise)."""
        if self.sphere_bed:
            return max(0.0, self["bed.roughness_height"] - self["bed.datum_below_top"])
        return 0.0

    @property
    def sphere_bed(self) -> bool:
        """Whether the flume has a bed of spheres, as a drag term or resolved."""
        return _sphere_bed(self["domain.kind"], self["bed.drag"], self["bed.model"])

    @property
    def roughness_top(self) -> float:
        """The level (m above the flume bed) at which the bed shear stress is read: the
        sphere tops h_d over a sphere bed, the flume bed otherwise."""
        return self["bed.roughness_height"] if self.sphere_bed else 0.0

    def shear_velocity(self, water_depth: float) -> float:
        """u*, m/s: `reference.shear_velocity` if given, else (g h_w S₀)^½ for the water
        depth h_w (m) above the datum (0 without a downhill slope)."""
        ref = self["reference.shear_velocity"]
        if ref > 0:
            return ref
        g, slope = self["domain.gravity"], self["domain.slope"]
        return math.sqrt(g * water_depth * slope) if slope > 0 and water_depth > 0 else 0.0

    @property
    def gauge_range(self) -> tuple[float, float]:
        """(first, last) surface-gauge position, m, with "auto" resolved."""
        L = self["domain.length"]
        a, b = self["surface.x_start"], self["surface.x_end"]
        return (0.1 * L if a == "auto" else float(a), 0.9 * L if b == "auto" else float(b))

    def expected_speed(self) -> float:
        """A scale of the flow speed, to check c₀ against (m/s)."""
        kind = self["domain.kind"]
        v = self["initial.velocity"]
        u0 = abs(v) if isinstance(v, float) else max((abs(u) for u in self["initial.profile_u"]), default=0.0)
        g = self["domain.gravity"]
        if kind == "box":
            return self["initial.speed"] if v == "taylor-green" else u0
        if kind == "channel":
            ny = self["domain.height"]
            nu = self["fluid.viscosity"]
            fx = abs(self["body_force.x"]) + abs(self.gravity_vector()[0])
            poiseuille = fx * ny * ny / (8 * nu) if nu > 0 else 0.0
            return max(u0, poiseuille)
        depth = self["domain.depth"] if kind == "flume" else max((b["y"][1] for b in self["domain.fluid_blocks"]), default=0.0)
        return max(u0, math.sqrt(g * depth))

    def _rough_bed_protocol(self, scheme: str, explicit: Mapping[str, Any]) -> None:
        """The values of the rough-bed recipe that follow from the column model, in the
        fields not given (schema.ROUGH_BED): c₀ at least 10× the column's largest speed
        (never below the scheme's floor, rounded up to a whole m/s), and under "sphysics"
        the paper's uniform start at the measured U (reference.mean_velocity), else the
        column's."""
        need_c0 = "fluid.sound_speed" not in explicit
        need_u0 = scheme == "sphysics" and "initial.velocity" not in explicit
        if not (need_c0 or need_u0):
            return
        try:
            col = solve_case(self)
        except CaseError:
            raise
        except (ValueError, RuntimeError):  # no streamwise forcing: no flow to size c₀ on
            return
        if need_c0:
            fastest = float(abs(col.u_ms).max())
            self._values["fluid.sound_speed"] = float(max(ROUGH_BED_MIN_SOUND_SPEED[scheme], math.ceil(10.0 * fastest)))
        if need_u0:
            ref = self._values["reference.mean_velocity"]
            self._values["initial.velocity"] = float(ref) if ref > 0 else float(col.depth_averaged_velocity_ms)

    def _column_if_solvable(self):
        """The column model of a flume whose flow it describes (a rough bed, or no closure:
        the laminar flow it warns of), None where it does not apply or finds no steady flow."""
        v = self._values
        if v["domain.kind"] != "flume" or self.gravity_vector()[0] + v["body_force.x"] <= 0:
            return None
        if not (self.sphere_bed or v["turbulence.model"] == "none"):
            return None
        try:
            return solve_case(self)
        except (ValueError, RuntimeError):
            return None

    # cross-field rules ----------------------------------------------------------------
    def _check_rules(self) -> None:
        v = self._values
        dx, kind = v["numerics.dx"], v["domain.kind"]
        support = 2 * self.h * (1 + v["numerics.neighbour_skin"])

        def rounded(key: str) -> None:
            n = round(v[key] / dx)
            if n < 1:
                raise CaseError(f"{key} ({v[key]:g} m) must be at least one particle spacing numerics.dx ({dx:g} m)")
            if abs(n * dx - v[key]) > 1e-9 * max(1.0, v[key]):
                self.notes.append(f"{key} {v[key]:g} m rounded to {n} × Δx = {n * dx:.6g} m")

        rounded("domain.length")
        periods = {"flume": ("domain.length",), "channel": ("domain.length",), "box": ("domain.length", "domain.height")}
        for key in periods.get(kind, ()):
            if v[key] < 3 * support:
                raise CaseError(f"{key} ({v[key]:g} m) must be at least 3 neighbour cells, 3 × 2h(1 + skin) = {3 * support:.4g} m, for a periodic domain")
        if kind == "flume":
            if v["domain.depth"] < 2 * dx:
                raise CaseError(f"domain.depth ({v['domain.depth']:g} m) must hold at least 2 particle layers (2Δx = {2 * dx:g} m)")
        if kind in ("tank", "box"):
            rounded("domain.height")
        if kind == "box":
            if v["domain.gravity"] != 0:
                raise CaseError(f"domain.gravity ({v['domain.gravity']:g} m/s²) must be 0 in a box: with no bed it only accelerates the whole fluid; body_force.x and body_force.y force a box flow")
        if v["fluid.background_pressure"] != 0 and kind not in ("box", "channel"):
            raise CaseError(f'fluid.background_pressure ({v["fluid.background_pressure"]:g} Pa) must be 0 for domain.kind = "{kind}": a free surface holds no background pressure (box and channel only)')
        if v["numerics.pressure_gradient"] == "split" and kind in ("flume", "channel"):
            key = "domain.depth" if kind == "flume" else "domain.height"
            if v["numerics.split_margin"] >= v[key]:
                raise CaseError(
                    f"numerics.split_margin ({v['numerics.split_margin']:g} m) must be below the water depth {key} ({v[key]:g} m): "
                    "the hydrostatic reference would end below the bed and the split would change nothing"
                )
        if v["time.stop"] == "converged" and kind != "flume":
            raise CaseError(f'time.stop ("converged") needs domain.kind = "flume", not "{kind}": the rule is on the depth-averaged velocity of a flume')
        if v["initial.velocity"] == "taylor-green":
            if kind != "box":
                raise CaseError(f'initial.velocity ("taylor-green") needs domain.kind = "box", not "{kind}"')
            if abs(round(v["domain.length"] / dx) - round(v["domain.height"] / dx)) > 0:
                raise CaseError(f"initial.velocity (\"taylor-green\") needs a square box: domain.height ({v['domain.height']:g} m) must equal domain.length ({v['domain.length']:g} m)")
        if v["initial.velocity"] == "standing-wave":
            if kind != "flume":
                raise CaseError(f'initial.velocity ("standing-wave") needs domain.kind = "flume", not "{kind}"')
            if v["domain.slope"] != 0 or v["body_force.x"] != 0 or v["bed.drag"] or v["bed.model"] != "drag":
                raise CaseError("initial.velocity (\"standing-wave\") is the wave on still water over a flat bed: domain.slope and body_force.x must be 0, bed.drag false and bed.model \"drag\"")
            if v["initial.wave_amplitude"] >= v["domain.depth"]:
                raise CaseError(f"initial.wave_amplitude ({v['initial.wave_amplitude']:g} m) must be below the water depth domain.depth ({v['domain.depth']:g} m)")
        if kind in ("channel", "tank"):
            if v["domain.height"] < 2 * dx:
                raise CaseError(f"domain.height ({v['domain.height']:g} m) must hold at least 2 particle layers (2Δx = {2 * dx:g} m)")
        if kind == "tank":
            blocks = v["domain.fluid_blocks"]
            if not blocks:
                raise CaseError('domain.fluid_blocks ([]) must list at least one fluid rectangle for domain.kind = "tank"')
            length, height = v["domain.length"], v["domain.height"]
            for i, b in enumerate(blocks):
                if b["x"][0] < 0 or b["x"][1] > length + 1e-12 or b["y"][0] < 0 or b["y"][1] > height + 1e-12:
                    raise CaseError(
                        f"domain.fluid_blocks[{i}] (x = {b['x']}, y = {b['y']} m) must lie inside the tank [0, {length:g}] × [0, {height:g}] m"
                    )
        if v["bed.drag"]:
            if kind != "flume":
                raise CaseError(f'bed.drag (true) needs domain.kind = "flume", not "{kind}"')
            if v["bed.roughness_height"] >= v["domain.depth"]:
                raise CaseError(
                    f"bed.roughness_height ({v['bed.roughness_height']:g} m) must be below the water depth domain.depth ({v['domain.depth']:g} m)"
                )
            if v["bed.roughness_height"] > v["bed.sphere_diameter"]:
                raise CaseError(
                    f"bed.roughness_height ({v['bed.roughness_height']:g} m) must not exceed bed.sphere_diameter ({v['bed.sphere_diameter']:g} m): the sphere tops sit at h_d"
                )
        if v["bed.model"] in ("resolved", "hybrid"):
            model = v["bed.model"]
            if kind != "flume":
                raise CaseError(f'bed.model ("{model}") needs domain.kind = "flume", not "{kind}"')
            if v["numerics.boundary"] != "dbc":
                raise CaseError(f'numerics.boundary ("{v["numerics.boundary"]}") must be "dbc" with bed.model = "{model}": the modified DBC mirrors across flat wall lines only')
            n = round(v["domain.length"] / v["bed.sphere_diameter"])
            if n < 1 or abs(n * v["bed.sphere_diameter"] - v["domain.length"]) > 1e-6 * v["domain.length"]:
                raise CaseError(f"domain.length ({v['domain.length']:g} m) must hold a whole number of spheres of bed.sphere_diameter ({v['bed.sphere_diameter']:g} m) with bed.model = \"{model}\": the bed repeats with the period")
            if not 0 < v["bed.roughness_height"] <= v["bed.sphere_diameter"]:
                raise CaseError(f"bed.roughness_height ({v['bed.roughness_height']:g} m) must be in (0, bed.sphere_diameter = {v['bed.sphere_diameter']:g} m] with bed.model = \"{model}\": the sphere tops above the flume bed")
        if v["bed.model"] == "hybrid":
            if not v["bed.drag"]:
                raise CaseError('bed.drag (false) must be true with bed.model = "hybrid": the drag term is what acts in its porous layer')
            top = v["bed.porous_fraction"] * v["bed.roughness_height"]
            if top < dx:
                raise CaseError(
                    f"bed.porous_fraction ({v['bed.porous_fraction']:g}) puts the porous layer's top {1000 * top:.3g} mm above the flume bed, less than one particle spacing numerics.dx ({1000 * dx:g} mm): "
                    f"the layer would hold no fluid; use at least {dx / v['bed.roughness_height']:.3g} or a smaller Δx"
                )
        if v["initial.velocity"] == "column":
            if kind != "flume":
                raise CaseError(f'initial.velocity ("column") needs domain.kind = "flume", not "{kind}"')
            if self.gravity_vector()[0] + v["body_force.x"] <= 0:
                raise CaseError('initial.velocity ("column") needs a downstream forcing: a positive domain.slope or body_force.x')
        if v["initial.velocity"] == "profile":
            ys, us = v["initial.profile_y"], v["initial.profile_u"]
            if len(ys) < 2 or len(ys) != len(us):
                raise CaseError(
                    f"initial.profile_y ({len(ys)} values) and initial.profile_u ({len(us)} values) must have the same length ≥ 2 when initial.velocity = \"profile\""
                )
            if any(b <= a for a, b in zip(ys, ys[1:])):
                raise CaseError("initial.profile_y must be strictly increasing")
        if kind == "flume" and v["surface.gauges"]:
            x0, x1 = self.gauge_range
            if not (x0 <= x1 <= v["domain.length"] + 1e-12):
                raise CaseError(
                    f"surface gauges from surface.x_start ({x0:g} m) to surface.x_end ({x1:g} m) "
                    f"must lie inside the flume [0, domain.length = {v['domain.length']:g} m], start ≤ end"
                )
        start = v["statistics.start"]
        if start == "steady" and kind != "flume":
            raise CaseError(f'statistics.start ("steady") needs domain.kind = "flume", not "{kind}": the window opens on the depth-averaged velocity of a flume')
        if start not in ("auto", "steady"):
            t_end = end_time(self)
            if start >= t_end:
                raise CaseError(
                    f"statistics.start ({start:g} s) must be before time.t_end ({t_end:g} s): the statistics window would be empty"
                )

    def _check_speeds(self) -> None:
        """Warnings of a flow that c₀ or the closure cannot carry as meant."""
        v = self._values
        c0, speed, what = v["fluid.sound_speed"], self.expected_speed(), "the expected flow speed"
        col = self._column_if_solvable()
        if col is not None:
            fastest = float(abs(col.u_ms).max())
            if fastest > speed:
                speed, what = fastest, "the column model's largest speed"
            h = float(col.y_m[-1]) - col.datum_m
            reynolds = col.depth_averaged_velocity_ms * h / v["fluid.viscosity"] if v["fluid.viscosity"] > 0 else math.inf
            if v["turbulence.model"] == "none" and reynolds > 2000:
                self.warnings.append(
                    f'turbulence.model = "none" in a flow of Reynolds number U h/ν = {reynolds:.3g} (the column model\'s U = {col.depth_averaged_velocity_ms:.3g} m/s '
                    f'over h = {h * 1e3:.3g} mm): the model flow will be laminar, and far faster than a turbulent one (above U h/ν ≈ 2000); '
                    f'turbulence.model = "mixing-length" is the validated closure'
                )
        if speed > 0 and c0 < 10 * speed:
            self.warnings.append(
                f"fluid.sound_speed ({c0:g} m/s) is below 10× {what} ({speed:.3g} m/s): density errors may exceed 1 %; "
                f"fluid.sound_speed = {math.ceil(10 * speed):g} would do"
            )
