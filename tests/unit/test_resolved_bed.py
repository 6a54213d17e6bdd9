"""bed.model = "resolved" (geometry.rs SphereSection): the case's rules and defaults, and still
water over the spheres of condition 1 at 3 mm in both sections."""
import numpy as np
import pytest

from flumesph import Case, CaseError, Simulation
from still_water import advance_and_check_hydrostatic


def still(section, **over):
    return Case.preset("condition-1").with_overrides({
        "bed.model": "resolved", "bed.section": section, "numerics.dx": 0.003, "domain.length": 0.1,
        "domain.slope": 0.0, "initial.velocity": "rest", "time.t_end": 0.5, **over})


def test_the_resolved_bed_takes_dbc_and_density_diffusion_unless_told_otherwise():
    c = still("centreline")
    assert (c["numerics.boundary"], c["numerics.density_diffusion"]) == ("dbc", "fourtakas")
    assert c.solver_config()["bed_drag"]["enabled"] is False  # the spheres are the resistance
    assert c.datum == pytest.approx(0.006) and c.roughness_top == 0.01 and c.sphere_bed
    assert still("centreline", **{"numerics.density_diffusion": "none"})["numerics.density_diffusion"] == "none"
    with pytest.raises(CaseError, match=r'numerics.boundary \("mdbc"\) must be "dbc" with bed.model = "resolved"'):
        still("centreline", **{"numerics.boundary": "mdbc"})
    with pytest.raises(CaseError, match=r"domain.length \(0.11 m\) must hold a whole number of spheres"):
        still("centreline", **{"domain.length": 0.11})
    with pytest.raises(CaseError, match=r'bed.model \("resolved"\) needs domain.kind = "flume"'):
        Case.preset("poiseuille").with_overrides({"bed.model": "resolved"})


@pytest.mark.parametrize("section", ["centreline", "staggered"])
def test_still_water_over_the_spheres_stays_hydrostatic(section):
    case = still(section)
    sim = Simulation(case)
    p = sim.particles()
    wall = p["is_wall"].astype(bool)
    # the spheres are there: wall particles up to just below the tops, none of the fluid in them
    top = 0.01 if section == "centreline" else 0.01 - 0.0125 * (1 - np.sqrt(0.75))
    assert top - 0.003 < p["y"][wall].max() < top
    # measured at 0.5 s: bias +0.6 %, scatter 0.6 % of ρ₀gH (flat DBC bed: −0.2 %, 1.3 %)
    advance_and_check_hydrostatic(case, sim)


def test_a_resolved_bed_run_writes_its_report_with_the_spheres_drawn(tmp_path):
    from flumesph.report import write_report

    case = still("centreline", **{"domain.slope": 0.004, "initial.velocity": 0.2, "time.t_end": 0.04, "statistics.start": 0.0, "statistics.interval": 0.01})
    Simulation(case, out=tmp_path / "r").run()
    page = write_report(tmp_path / "r").read_text()
    assert "fig09_contours.png" in page and "fig11_shear_contours.png" in page
