"""The Simulation API: stepping, particle access, probes, outputs, interruption."""
import json
import os
import signal
import threading
import xml.etree.ElementTree as ET

import numpy as np
import pandas as pd
import pytest

import flumesph
from flumesph import Case, OutputError, Simulation
from flumesph.output import vtp_bytes


def test_advance_to_and_particles(tiny_flume):
    sim = Simulation(tiny_flume)
    p0 = sim.particles()
    assert set(p0) >= {"x", "y", "u", "v", "rho", "p", "mass", "is_wall", "id"}
    n = len(p0["x"])
    assert sim.n_fluid + sim.n_wall == n
    sim.advance_to(0.001)
    assert 0.001 <= sim.time < 0.001 + 2 * sim.dt
    assert sim.steps > 0
    p1 = sim.particles()
    # nothing lost, mass exactly constant (compare by id: particles are re-sorted)
    assert len(p1["x"]) == n
    m0 = p0["mass"][np.argsort(p0["id"])]
    m1 = p1["mass"][np.argsort(p1["id"])]
    assert np.array_equal(m0, m1)
    # walls do not move
    w0 = np.sort(p0["x"][p0["is_wall"]])
    w1 = np.sort(p1["x"][p1["is_wall"]])
    assert np.array_equal(w0, w1)


def test_same_case_same_bits(tiny_flume):
    a, b = Simulation(tiny_flume), Simulation(tiny_flume)
    a.advance_to(0.001)
    b.advance_to(0.001)
    pa, pb = a.particles(), b.particles()
    for k in ("x", "y", "u", "v", "rho"):
        assert np.array_equal(pa[k], pb[k])


def test_thread_counts_give_the_same_bits(tiny_flume):
    runs = []
    for t in (1, 2):
        sim = Simulation(tiny_flume.with_overrides({"numerics.threads": t}))
        sim.advance_to(0.001)
        runs.append(sim.particles())
    for k in ("x", "y", "u", "v", "rho"):
        assert np.array_equal(runs[0][k], runs[1][k])


def test_probe_reproduces_a_uniform_state(tiny_flume):
    # At start-up the fluid moves at 0.28 m/s everywhere: the Shepard interpolation of a
    # constant is exact (to rounding) wherever the kernel sees fluid.
    sim = Simulation(tiny_flume)
    ys = np.linspace(0.002, 0.010, 5)
    q = sim.probe(np.full_like(ys, 0.015), ys)
    assert np.allclose(q["u"], 0.28, rtol=1e-12)
    assert np.allclose(q["v"], 0.0, atol=1e-15)
    assert np.all(q["shepard"] > 0.5)
    # far above the water: no fluid in the support
    far = sim.probe([0.015], [0.5])
    assert far["shepard"][0] == 0.0 and np.isnan(far["u"][0])


def test_run_writes_the_run_directory(tiny_flume, tmp_path):
    out = tmp_path / "run"
    sim = Simulation(tiny_flume, out=out)
    summary = sim.run()
    for name in ("case.toml", "summary.json", "timeseries.csv", "snapshots/particles.pvd"):
        assert (out / name).is_file(), name
    assert Case.from_toml(out / "case.toml") == tiny_flume
    s = json.loads((out / "summary.json").read_text())
    assert s == json.loads(json.dumps(summary))
    for key in ("case", "n_fluid", "n_wall", "steps", "t_end_s", "wall_time_s", "particle_steps_per_s", "depth_averaged_velocity_ms", "water_depth_mm", "surface_sigma_mm", "bed_shear_stress_pa", "fitted_ks_mm", "velocity_msep_pct", "steady_time_s"):
        assert key in s
    assert s["status"] == "completed" and s["t_end_s"] >= 0.002
    ts = pd.read_csv(out / "timeseries.csv")
    assert ts["time_s"].is_monotonic_increasing and len(ts) >= 4
    assert np.allclose(ts["total_mass_kg"], ts["total_mass_kg"][0], rtol=1e-13)
    snaps = sorted((out / "snapshots").glob("*.vtp"))
    assert len(snaps) >= 3
    root = ET.fromstring((out / "snapshots" / "particles.pvd").read_text())
    assert len(root.findall(".//DataSet")) == len(snaps)


def test_existing_directory_is_not_overwritten(tiny_flume, tmp_path):
    out = tmp_path / "run"
    out.mkdir()
    (out / "keep.txt").write_text("precious")
    with pytest.raises(OutputError, match="--force"):
        Simulation(tiny_flume, out=out)
    assert (out / "keep.txt").read_text() == "precious"
    Simulation(tiny_flume, out=out, force=True)
    assert not (out / "keep.txt").exists()


def test_vtp_is_valid_vtk_xml(tiny_flume):
    import base64

    sim = Simulation(tiny_flume)
    p = sim.particles()
    root = ET.fromstring(vtp_bytes(p, 0.5))
    piece = root.find("PolyData/Piece")
    n = int(piece.get("NumberOfPoints"))
    assert n == len(p["x"])
    pts = piece.find("Points/DataArray")
    raw = base64.b64decode(pts.text)
    nbytes = np.frombuffer(raw[:4], dtype=np.uint32)[0]
    # header (4 bytes, base64 of 4 bytes = 8 chars) then the payload
    payload = base64.b64decode(pts.text[8:])
    xyz = np.frombuffer(payload, dtype=np.float64).reshape(-1, 3)
    assert nbytes == n * 3 * 8
    assert np.array_equal(xyz[:, 0], p["x"]) and np.array_equal(xyz[:, 1], p["y"])
    names = {a.get("Name") for a in piece.findall("PointData/DataArray")}
    assert {"velocity", "rho", "p", "mass", "id", "is_wall"} <= names


def test_ctrl_c_stops_cleanly_with_outputs(tmp_path):
    case = Case.preset("flume").with_overrides({"domain.length": 0.03, "domain.depth": 0.012, "numerics.dx": 0.002, "time.t_end": 100.0})
    out = tmp_path / "run"
    sim = Simulation(case, out=out)
    timer = threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        sim.run()
    timer.cancel()
    s = json.loads((out / "summary.json").read_text())
    assert s["status"] == "interrupted"
    assert 0 < s["t_end_s"] < 100.0 and s["steps"] == sim.steps
    assert (out / "timeseries.csv").is_file()
    # the state is consistent: the run can go on
    t = sim.time
    sim.advance_to(t + 0.001)
    assert sim.time > t


def test_gil_is_released_while_stepping(tiny_flume):
    # Another Python thread makes progress while the solver steps.
    case = tiny_flume.with_overrides({"time.t_end": 1.0})
    sim = Simulation(case)
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(1)

    th = threading.Thread(target=count)
    th.start()
    sim.advance_to(0.02)
    stop.set()
    th.join()
    assert len(ticks) > 1000


def test_mdbc_is_refused_for_a_tank_with_the_field_named():
    # The modified DBC mirrors wall particles across flat wall lines; a tank's corners are
    # not covered (numerics.md, "Walls"), so the core refuses it instead of leaking fluid.
    from flumesph.errors import CaseError

    case = Case.preset("still-water").with_overrides({"numerics.boundary": "mdbc", "numerics.wall_layers": 6})
    with pytest.raises(CaseError, match="numerics.boundary"):
        Simulation(case)


def test_the_shift_in_the_continuity_runs_in_mixed_precision_as_in_f64():
    # Every option works in both precisions: the mixed loop gathers the shift velocities
    # beside its 64-byte records. Over 40 steps the two stay at f32 rounding of each other.
    import numpy as np

    base = Case.preset("condition-1").with_overrides({
        "numerics.dx": 0.003, "domain.length": 0.06, "numerics.shifting": 2.0, "numerics.shifting_continuity": True, "numerics.threads": 1})
    runs = {}
    for precision in ("f64", "mixed"):
        sim = Simulation(base.with_overrides({"numerics.precision": precision}))
        sim._solver.step(40)
        runs[precision] = sim.particles()
    a, b = runs["f64"], runs["mixed"]
    fluid = ~a["is_wall"].astype(bool)
    assert abs(b["u"][fluid].mean() / a["u"][fluid].mean() - 1) < 1e-5
    assert np.max(np.abs(b["rho"] - a["rho"])) < 1e-4 * 1000.0


def test_progress_bar_shows_the_step_rate_once_separated():
    # tqdm puts its own ", " before a postfix; the format must not add a second one.
    import io

    from flumesph.simulation import _progress_bar

    bar = _progress_bar(2.0, 0.0)
    bar.fp = io.StringIO()
    bar.set_postfix_str("10 steps, 5 steps/s", refresh=False)
    bar.update(0.5)
    text = str(bar)
    bar.close()
    assert "t = 0.500/2.000 s" in text
    assert "<" in text and ", 10 steps, 5 steps/s]" in text
    assert ", ," not in text


@pytest.mark.parametrize("dx", [0.0015, 0.002, 0.003])
def test_the_laid_out_depth_is_the_case_depth_at_every_spacing(dx):
    """Condition 1's 46 mm is no multiple of 1.5, 2 or 3 mm; the layout puts round(H/Δx) rows
    H/round(H/Δx) apart: the top row's half cell ends on the surface within 1 % of Δx, the
    particles' volumes m/ρ fill L × H exactly, and each particle's mass is ρΔxΔy with ρ the
    Tait density of the hydrostatic pressure at its height, so the start is hydrostatic."""
    case = Case.preset("condition-1").with_overrides({"numerics.dx": dx})
    p = Simulation(case).particles()
    fluid = ~p["is_wall"].astype(bool)
    H, L = case["domain.depth"], round(case["domain.length"] / dx) * dx
    dy = case.row_spacing
    assert abs(p["y"][fluid].max() + dy / 2 - H) < 0.01 * dx
    assert np.sum(p["mass"][fluid] / p["rho"][fluid]) == pytest.approx(L * H, rel=1e-12)
    assert np.sum(p["mass"][fluid]) == pytest.approx(np.sum(p["rho"][fluid]) * dx * dy, rel=1e-12)
    # hydrostatic start: the density of each row follows the EOS at ρ₀ g cosθ (H − y)
    rho0, c0 = case["fluid.density"], case["fluid.sound_speed"]
    y = p["y"][fluid]
    expected = rho0 * (1 + 7 * rho0 * 9.81 * np.cos(np.arctan(case["domain.slope"])) * (H - y) / (rho0 * c0**2)) ** (1 / 7)
    assert np.allclose(p["rho"][fluid], expected, rtol=1e-12)
