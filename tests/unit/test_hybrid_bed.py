"""bed.model = "hybrid" (geometry.rs SphereSection::with_porous_top, physics.md "The hybrid
bed"): the resolved bed's caps over a porous layer in which the drag acts. The case's rules,
the layout, and still water over it (the drag's own placement is tested in the core,
tests/integration/hybrid_bed.rs)."""
import numpy as np
import pytest

from flumesph import Case, CaseError, Simulation
from still_water import advance_and_check_hydrostatic


def hybrid(**over):
    return Case.preset("condition-1").with_overrides({
        "bed.model": "hybrid", "numerics.dx": 0.003, "domain.length": 0.1, "domain.slope": 0.0,
        "initial.velocity": "rest", "time.t_end": 0.5, **over})


def test_the_hybrid_bed_has_the_drag_in_its_layer_and_the_resolved_beds_walls():
    c = hybrid()
    assert (c["numerics.boundary"], c["numerics.density_diffusion"]) == ("dbc", "fourtakas")
    drag = c.solver_config()["bed_drag"]
    assert drag["enabled"] is True and drag["layer_top"] == pytest.approx(0.5 * c["bed.roughness_height"])
    assert c.sphere_bed and c.roughness_top == c["bed.roughness_height"]
    with pytest.raises(CaseError, match=r'bed.drag \(false\) must be true with bed.model = "hybrid"'):
        hybrid(**{"bed.drag": False})
    with pytest.raises(CaseError, match=r"bed.porous_fraction \(0.2\) puts the porous layer.s top 2 mm above the flume bed, less than one particle spacing"):
        hybrid(**{"bed.porous_fraction": 0.2})
    with pytest.raises(CaseError, match=r"bed.porous_fraction \(1.0\) is out of range: must be a number in \(0, 1\)"):
        hybrid(**{"bed.porous_fraction": 1.0})
    with pytest.raises(CaseError, match=r'numerics.boundary \("mdbc"\) must be "dbc" with bed.model = "hybrid"'):
        hybrid(**{"numerics.boundary": "mdbc"})


def test_still_water_fills_the_layer_under_the_caps_and_stays_hydrostatic():
    case = hybrid()
    yp = 0.5 * case["bed.roughness_height"]
    sim = Simulation(case)
    p = sim.particles()
    wall = p["is_wall"].astype(bool)
    # walls in the caps and the flume bed only; fluid in the layer, under the caps too
    # (where a whole circle would be solid: within D/2 of a centre)
    assert not np.any(wall & (p["y"] > 0) & (p["y"] < yp))
    D = case["bed.sphere_diameter"]
    centres = (np.arange(round(case["domain.length"] / D)) + 0.5) * D
    layer = ~wall & (p["y"] < yp)
    near_centre = np.min(np.abs(p["x"][layer][:, None] - centres[None, :]), axis=1) < 0.25 * D
    assert layer.sum() > 0 and near_centre.sum() > 0, (layer.sum(), near_centre.sum())
    # the same bounds as over the resolved bed (tests/unit/test_resolved_bed.py)
    p = advance_and_check_hydrostatic(case, sim)
    f = ~p["is_wall"].astype(bool)
    # the layer's water stays in the layer: still water has nowhere to go
    assert np.sum(f & (p["y"] < yp)) == pytest.approx(layer.sum(), rel=0.1)


def test_the_column_of_a_resolved_or_hybrid_bed_says_it_is_the_drag_models():
    import json

    from flumesph_cli import run_cli

    drag = json.loads(run_cli("column", "condition-1").stdout)
    for model in ("hybrid", "resolved"):
        r = run_cli("column", "condition-1", "--set", f"bed.model={model}")
        assert r.returncode == 0, r.stderr
        assert f'note: bed.model = "{model}": the column model has the drag model\'s bed' in r.stderr
        assert json.loads(r.stdout)["depth_averaged_velocity_ms"] == drag["depth_averaged_velocity_ms"]
