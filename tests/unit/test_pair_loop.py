"""The pair loop's instruction set (numerics.pair_loop; crates/flumesph-core/src/cpu.rs): picked
from the CPU at run time, named in summary.json and the bench JSON, pinned by the case, refused
where the CPU (or FLUMESPH_PAIR_LOOP_CAP, which runs a process as a smaller CPU would) lacks it."""
import json
import os

import numpy as np
import pytest

from flumesph import Case, CaseError, Simulation, _core

from flumesph_cli import one_error_line, run_cli


def tiny(**sets):
    return Case.preset("condition-1").with_overrides({"numerics.dx": 0.003, "domain.length": 0.03, "time.t_end": 5e-4, "numerics.threads": 1, **sets})


def test_this_cpu_runs_the_portable_loop_and_auto_is_its_best():
    assert _core.CPU_PAIR_LOOPS[0] == "portable"
    best = _core.CPU_PAIR_LOOPS[-1]
    for precision in ("f64", "mixed"):
        assert _core.pair_loop(precision) == _core.pair_loop(precision, best) == _core.PAIR_LOOPS[precision]
    with pytest.raises(ValueError, match="numerics.pair_loop"):
        _core.pair_loop("f64", "sse9")


@pytest.mark.parametrize("isa", _core.CPU_PAIR_LOOPS)
def test_every_loop_this_cpu_runs_gives_the_f64_bits_of_auto_and_names_itself(tmp_path, isa):
    auto = Simulation(tiny())
    auto.advance_to(5e-4)
    pinned = Simulation(tiny(**{"numerics.pair_loop": isa}), out=tmp_path / isa)
    pinned.run(progress=False)
    assert pinned.steps == auto.steps
    for k in ("x", "y", "u", "v", "rho", "p"):
        assert np.array_equal(pinned.particles()[k], auto.particles()[k]), (isa, k)
    summary = json.loads((tmp_path / isa / "summary.json").read_text())
    assert summary["pair_loop"] == _core.pair_loop("f64", isa)


def test_a_loop_the_process_may_not_run_is_refused_naming_the_field(tmp_path):
    env = {**os.environ, "FLUMESPH_PAIR_LOOP_CAP": "portable"}
    r = run_cli("run", "condition-1", "--out", str(tmp_path / "r"), "--no-progress", "--set", "numerics.dx=0.003",
                "--set", "domain.length=0.03", "--set", "time.t_end=5e-4", "--set", 'numerics.pair_loop="avx2"', env=env)
    line = one_error_line(r)
    assert "numerics.pair_loop" in line and '"avx2"' in line and "runs: auto, portable" in line, line
    r = run_cli("bench", "--case", "condition-1", "--steps", "3", "--repeats", "1", "--threads", "1", "--set", "numerics.dx=0.003", env=env)
    assert r.returncode == 0, r.stderr
    report = json.loads(r.stdout)
    assert report["cpu_pair_loops"] == ["portable"] and report["pair_loop"] == "f64, blocks of 4 neighbours (portable)"
