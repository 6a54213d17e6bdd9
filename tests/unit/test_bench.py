"""flumesph.bench through `flumesph bench`: the JSON it prints, per thread count."""
import json

from flumesph_cli import run_cli


def test_bench_prints_json():
    r = run_cli("bench", "--case", "poiseuille", "--steps", "20", "--threads", "1,2")
    assert r.returncode == 0, r.stderr
    b = json.loads(r.stdout)
    assert set(b["particle_steps_per_s"]) == {"1", "2"}
    assert all(v > 0 for v in b["particle_steps_per_s"].values())
    assert b["precision"] == "f64" and b["n_particles"] > 0
    assert b["pair_loop"].startswith("f64, blocks of ")
    assert "forces" in b["stages_s"]["1"]
    assert set(b["run_path_particle_steps_per_s"]) == {"1", "2"}
    assert all(v > 0 for v in b["run_path_particle_steps_per_s"].values())
