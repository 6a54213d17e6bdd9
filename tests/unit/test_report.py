"""The surface finder on a lattice with a known surface, the run-directory outputs that
xarray/pandas open, and `flumesph report` on a tiny run."""
import re
import subprocess
import sys

import numpy as np
import pytest
import xarray as xr

from flumesph import Case, Simulation
from flumesph.surface import SurfaceGauges


def lattice(dx=0.003):
    """Condition-1 geometry at rest: the fluid is a square lattice whose top row sits at
    y_top; its geometric surface is y_top + Δx/2 (each particle fills a Δx × Δx cell)."""
    case = Case.preset("condition-1").with_overrides({"numerics.dx": dx, "initial.velocity": 0.0, "domain.slope": 0.0, "bed.drag": False, "turbulence.model": "none"})
    return case, Simulation(case)


@pytest.mark.parametrize("dx", [0.003, 0.0015])
def test_surface_finder_on_a_lattice(dx):
    case, sim = lattice(dx)
    p = sim.particles()
    top = p["y"][~p["is_wall"]].max()
    # ∇·r is 1 where the kernel support is half full: at the geometric surface exactly
    g = SurfaceGauges(case.with_overrides({"surface.threshold": 1.0}))
    assert np.all(np.abs(g.measure(sim) - (top + dx / 2)) < 0.1 * dx)
    # the paper's threshold 1.4 sits a third of a spacing below the top row (measured
    # on this lattice, h = 1.5Δx cubic spline): a known, resolution-proportional offset
    g14 = SurfaceGauges(case)
    assert np.all(np.abs(g14.measure(sim) - (top - 0.33 * dx)) < 0.1 * dx)


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("rep") / "run"
    case = Case.preset("condition-1").with_overrides({
        "numerics.dx": 0.003, "initial.velocity": "column", "time.t_end": 0.3, "statistics.start": 0.1,
        "output.snapshot_interval": 0.15, "output.timeseries_interval": 0.01,
    })
    Simulation(case, out=out).run()
    return out


def test_outputs_open_in_xarray_and_pandas(tiny_run):
    import pandas as pd

    st = xr.open_dataset(tiny_run / "stats.nc")
    assert st.u.attrs["units"] == "m/s" and st.y.attrs["units"] == "m" and st.u.dims == ("y", "x")
    sf = xr.open_dataset(tiny_run / "surface.nc")
    assert sf.elevation.dims == ("time", "x") and sf.sizes["x"] == 65 and sf.elevation.attrs["units"] == "m"
    assert np.all(np.diff(sf.time.values) > 0)
    prof = pd.read_csv(tiny_run / "profiles.csv")
    assert {"y_m", "u_ms", "tau_pa", "column_u_ms"} <= set(prof.columns)
    ts = pd.read_csv(tiny_run / "timeseries.csv")
    assert ts["time_s"].is_monotonic_increasing


def test_report_renders_every_figure(tiny_run):
    r = subprocess.run([sys.executable, "-m", "flumesph", "report", str(tiny_run)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    page = (tiny_run / "report" / "index.html").read_text()
    images = re.findall(r'<img src="([^"]+)"', page)
    assert len(images) == 9, images
    for name in images:
        data = (tiny_run / "report" / name).read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 5000, name
    assert "Depth-averaged velocity" in page and "0.28" in page  # the measured U beside the run's
    # the first lines: U with its interval and drift beside Table 1 and the column model, the
    # steady test, the depth likewise, σ against its still-water floor, the celerity or why not,
    # and who carries the stress above the bed (shares that add to 100 %, within rounding)
    head = page[page.index('<ul class="headline">'):page.index("</ul>")]
    u_line, steady, depth, sigma, celerity, stress = re.findall(r"<li>(.*?)</li>", head)
    shares = [int(v) for v in re.findall(r"(-?\d+) %", stress)]
    assert len(shares) == 4 and abs(sum(shares) - 100) <= 2 and "closure" in stress and "numerical" in stress, stress
    assert re.search(r"U = 0\.\d{4} ± 0\.\d{4} m/s", u_line) and "Table 1" in u_line and "column model" in u_line and "drift" in u_line, u_line
    assert steady.startswith("Steady test"), steady
    assert re.search(r"h_w above the datum = \d+\.\d\d (± \d\.\d\d )?mm", depth) and "measured 39 mm" in depth, depth
    assert "still water at this Δx reads" in sigma and "Table 2" in sigma, sigma
    assert "travel" in celerity, celerity


def test_report_of_a_non_run_directory_is_a_clear_error(tmp_path):
    r = subprocess.run([sys.executable, "-m", "flumesph", "report", str(tmp_path)], capture_output=True, text=True)
    assert r.returncode == 2 and "not a run directory" in r.stderr


@pytest.mark.slow
def test_report_page_renders_in_headless_chromium(tiny_run, tmp_path):
    """The page, opened offline in a real browser (Debian's chromium: `make test-slow`
    installs it), shows its figures: in a 1200 × 4000 screenshot, measured on a condition-1
    report, 7.5 % of the pixels are dark with the figures and 1.1 % (text, broken-image
    icons) when the images are missing; 4 % separates the two."""
    import shutil

    import matplotlib.image as mpimg

    browser = shutil.which("chromium") or shutil.which("chromium-browser")
    if browser is None:
        pytest.skip("chromium is not installed (make test-slow installs it)")
    subprocess.run([sys.executable, "-m", "flumesph", "report", str(tiny_run)], check=True, capture_output=True)
    shot = tmp_path / "page.png"
    page = (tiny_run / "report" / "index.html").resolve().as_uri()
    subprocess.run([browser, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars", "--window-size=1200,4000", f"--screenshot={shot}", page],
                   check=True, capture_output=True, timeout=120)
    img = mpimg.imread(shot)[..., :3]
    ink = np.mean(img.min(axis=2) < 0.9)
    assert ink > 0.04, ink
