"""time.stop = "converged": the stop rule, its honest interval, and what summary.json says."""
import math

import numpy as np
import pytest

import flumesph
from flumesph import CaseError
from flumesph.column import end_time, min_window
from flumesph.statistics import uncertainty95


def test_the_uncertainty_adds_the_drift_across_the_window():
    # a stationary series: the drift term is small against the interval of the mean
    rng = np.random.default_rng(3)
    t = np.arange(0, 20, 0.05)
    flat = uncertainty95(t, 0.3 + 0.001 * rng.standard_normal(t.size))
    assert flat["u95"] == pytest.approx(flat["ci95"], rel=0.5)
    # a drift of −0.1 %/s over 20 s adds 2 % of the mean, whatever the noise
    drifting = uncertainty95(t, 0.3 * (1 - 0.001 * t) + 0.001 * rng.standard_normal(t.size))
    assert drifting["drift_pct_per_s"] == pytest.approx(-0.1, rel=0.15)
    assert drifting["u95"] >= 0.02 * 0.3 * 0.95 and drifting["u95"] > 3 * drifting["ci95"]


def test_converged_is_capped_at_the_fixed_windows_end():
    c = flumesph.Case.preset("condition-1").with_overrides({"time.stop": "converged"})
    fixed = flumesph.Case.preset("condition-1")
    assert end_time(c) == end_time(fixed)  # 2.5 T: stopping when converged never runs longer
    assert min_window(c) == pytest.approx(0.4 * end_time(fixed))  # T
    with pytest.raises(CaseError, match=r'time.stop \("converged"\) needs domain.kind = "flume"'):
        flumesph.Case.preset("still-water").with_overrides({"time.stop": "converged"})


def quick(**over):
    base = {"numerics.dx": 0.003, "numerics.threads": 1, "statistics.start": 0.3, "statistics.min_window": 0.5, "time.stop": "converged", "output.snapshot_interval": 1.0}
    return flumesph.Case.preset("condition-1").with_overrides({**base, **over})


def test_a_run_stops_when_its_window_is_converged(tmp_path):
    # condition 1 at 3 mm from the column profile, a 2 % tolerance and a 0.5 s minimum window:
    # the rule ends it long before its 5 s cap, and says so
    case = quick(**{"statistics.tolerance": 0.02, "time.t_end": 5.0})
    s = flumesph.Simulation(case, out=tmp_path / "run").run()
    assert s["stop_reason"] == "converged" and s["converged"] is True
    assert 0.8 <= s["t_end_s"] < 5.0
    assert s["depth_averaged_velocity_u95_ms"] <= 0.02 * s["depth_averaged_velocity_ms"]
    assert s["depth_averaged_velocity_u95_ms"] >= s["depth_averaged_velocity_ci95_ms"]
    assert s["window_steady"] is True


def test_a_run_that_does_not_converge_says_so_at_its_cap():
    case = quick(**{"statistics.tolerance": 1e-6, "time.t_end": 1.0})
    s = flumesph.Simulation(case).run()
    assert s["stop_reason"] == "t_end" and s["converged"] is False
    assert s["t_end_s"] == pytest.approx(1.0, abs=1e-3)
    assert math.isfinite(s["depth_averaged_velocity_u95_ms"])


def test_a_fixed_run_reports_whether_its_window_would_have_converged():
    s = flumesph.Simulation(quick(**{"time.stop": "t_end", "time.t_end": 1.0, "statistics.tolerance": 0.5})).run()
    assert (s["stop"], s["stop_reason"], s["converged"]) == ("t_end", "t_end", True)


def test_the_expected_wall_time_counts_the_steps_left():
    # no timing is asserted (machines differ): the parts add up and the steps are t_end / Δt
    sim = flumesph.Simulation(quick(**{"time.t_end": 2.0, "time.stop": "t_end"}))
    e = sim.expected_wall_time(probe_s=0.2)
    assert e["steps"] == pytest.approx(2.0 / e["dt_s"])
    assert e["stepping_s"] == pytest.approx((sim.n_fluid + sim.n_wall) * e["steps"] / e["particle_steps_per_s"])
    assert e["still_tank_s"] > 0  # condition 1 has surface gauges: its noise floor is measured
    assert e["total_s"] == pytest.approx(1.012 * e["stepping_s"] + e["still_tank_s"] + 3.0)
    assert sim.summary["expected_wall_time_s"] == e["total_s"]
    assert sim.summary["expected_soonest_wall_time_s"] is None  # no converged stop to expect
    assert sim.steps == 0  # the probe is a solver of its own


# statistics.start = "steady": the window opens when the flow has settled, not at a fixed time
def test_the_opening_test_waits_for_a_flat_trailing_stretch():
    from flumesph.statistics import trailing_is_steady

    t = np.arange(0, 4, 0.05)
    u = np.where(t < 2, 0.2 + 0.05 * t, 0.3)  # a ramp of +25 %/s to 2 s, then flat
    opens = [trailing_is_steady(t[: k + 1], u[: k + 1], 1.0, 0.02, 0.005) for k in range(len(t))]
    first = t[opens.index(True)]
    assert first == pytest.approx(3.0, abs=0.051)  # one span after the ramp ends, not before
    assert not trailing_is_steady(t[:10], u[:10], 1.0, 0.02, 0.005)  # too short a series: no


def test_a_steady_start_opens_the_window_when_the_test_passes_and_stops_converged(tmp_path):
    from flumesph.statistics import trailing_is_steady

    case = quick(**{"statistics.start": "steady", "statistics.tolerance": 0.02, "time.t_end": 5.0})
    sim = flumesph.Simulation(case, out=tmp_path / "run")
    s = sim.run()
    start = s["statistics_start_s"]
    st = sim.statistics
    t, u = np.asarray(st.t), np.asarray(st.u_da)
    k = int(np.flatnonzero(t == start)[0])
    # the first sample at which the trailing half of the minimum window (0.25 s) is steady
    assert trailing_is_steady(t[: k + 1], u[: k + 1], 0.25, case["statistics.steady_tolerance"], case["statistics.drift_tolerance"])
    assert not any(trailing_is_steady(t[: j + 1], u[: j + 1], 0.25, case["statistics.steady_tolerance"], case["statistics.drift_tolerance"]) for j in range(k))
    assert start >= 0.25 - 1e-9
    assert s["stop_reason"] == "converged" and s["t_end_s"] < 5.0
    assert s["t_end_s"] - start >= 0.5 - 0.05  # the minimum window still holds
    assert s["statistics_samples"] == int(np.sum(t >= start))
    gauges_t = np.asarray(sim.gauges.t)
    assert gauges_t.size and gauges_t[0] >= start and gauges_t[0] - start < case["surface.interval"] + 1e-9


def test_a_window_that_never_opens_says_so(tmp_path):
    import json

    case = quick(**{"statistics.start": "steady", "statistics.steady_tolerance": 1e-9, "time.t_end": 0.6})
    s = flumesph.Simulation(case, out=tmp_path / "run").run()
    assert s["statistics_start_s"] is None and s["converged"] is False and s["stop_reason"] == "t_end"
    assert s["depth_averaged_velocity_ms"] is None
    assert json.loads((tmp_path / "run" / "summary.json").read_text(), parse_constant=lambda c: pytest.fail(f"summary.json holds {c}"))


def test_a_steady_start_resumes_bit_identically(tmp_path):
    case = quick(**{"statistics.start": "steady", "statistics.tolerance": 1e-6, "time.t_end": 0.8})
    whole = flumesph.Simulation(case).run()
    first = flumesph.Simulation(case.with_overrides({"time.t_end": 0.1}), out=tmp_path / "run")
    first.run()  # ends before the window opens (0.25 s at the earliest)
    assert first.summary["statistics_start_s"] is None
    rest = flumesph.Simulation.load(tmp_path / "run", overrides={"time.t_end": 0.8}).run()
    for key in ("statistics_start_s", "depth_averaged_velocity_ms", "water_depth_mm", "statistics_samples", "surface_sigma_mm"):
        assert rest[key] == whole[key], key


def test_a_steady_start_is_for_flumes():
    with pytest.raises(CaseError, match=r'statistics.start \("steady"\) needs domain.kind = "flume"'):
        flumesph.Case.preset("still-water").with_overrides({"statistics.start": "steady"})


def test_a_converged_run_expects_between_its_soonest_stop_and_its_cap():
    from flumesph.column import opening_span

    for start, opens in (("steady", None), (0.3, 0.3)):
        case = quick(**{"statistics.start": start, "time.t_end": 2.0})
        sim = flumesph.Simulation(case)
        e = sim.expected_wall_time(probe_s=0.2)
        assert (sim.summary["expected_soonest_wall_time_s"], sim.summary["expected_wall_time_s"]) == (e["soonest_total_s"], e["total_s"])
        soonest = (opening_span(case) if opens is None else opens) + min_window(case)
        assert e["soonest_stop_s"] == pytest.approx(soonest)
        assert e["still_tank_s"] + 3.0 < e["soonest_total_s"] < e["total_s"]
        assert e["soonest_total_s"] - e["still_tank_s"] - 3.0 == pytest.approx((e["total_s"] - e["still_tank_s"] - 3.0) * soonest / 2.0)


def test_the_cli_gives_a_converged_runs_expected_time_as_a_range(tmp_path):
    import re

    from flumesph_cli import run_cli

    r = run_cli("run", "condition-1", "--out", str(tmp_path / "run"), "--no-progress", "--set", "numerics.dx=0.003", "--set", "numerics.threads=1",
                "--set", "time.stop=converged", "--set", "statistics.start=steady", "--set", "statistics.min_window=0.1", "--set", "time.t_end=0.3")
    assert r.returncode == 0, r.stderr
    line = next(l for l in r.stderr.splitlines() if l.startswith("expected wall time:"))
    m = re.search(r'at most, from .* \(time.stop = "converged" ends it between t = ([\d.]+) and 0.3 s\)', line)
    assert m and float(m.group(1)) == pytest.approx(0.15, abs=1e-3), line  # the steady start's 0.05 s span + the 0.1 s window


def test_the_soonest_stop_is_the_opening_plus_the_minimum_window():
    from flumesph.column import relaxation_time, soonest_stop

    c = flumesph.Case.preset("condition-1").with_overrides({"time.stop": "converged"})
    T = relaxation_time(c)
    assert soonest_stop(c) == pytest.approx(2 * T)  # the window from T, at least T long
    assert soonest_stop(c.with_overrides({"statistics.start": "steady"})) == pytest.approx(1.5 * T)  # opens after T/2 at the soonest
    assert soonest_stop(c.with_overrides({"statistics.min_window": 100.0})) == pytest.approx(end_time(c))  # never past the cap
