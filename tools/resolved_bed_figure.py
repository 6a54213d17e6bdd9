"""docs/figures/resolved_bed.png: the particles of bed.model = "resolved" over two of
condition 1's spheres at Δx = 1.5 mm, in both sections, with the circles, the sphere tops
h_d, the datum y₀ and the zero-plane the closure measures from:

    python tools/resolved_bed_figure.py [OUT.png]"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from flumesph import Case, Simulation

out = sys.argv[1] if len(sys.argv) > 1 else "docs/figures/resolved_bed.png"
fig, axes = plt.subplots(1, 2, figsize=(11, 3.6), sharey=True)
for ax, section in zip(axes, ("centreline", "staggered")):
    case = Case.preset("condition-1").with_overrides({"bed.model": "resolved", "bed.section": section, "domain.length": 0.05, "time.t_end": 0.01})
    p = Simulation(case).particles()
    wall = p["is_wall"].astype(bool)
    D, hd = case["bed.sphere_diameter"], case["bed.roughness_height"]
    r = 0.5 * D if section == "centreline" else np.sqrt(0.25 * D * D - (0.25 * D) ** 2)
    show = p["y"] < 0.02
    ax.plot(1e3 * p["x"][show & ~wall], 1e3 * p["y"][show & ~wall], ".", ms=2.5, color="tab:blue", label="fluid")
    ax.plot(1e3 * p["x"][show & wall], 1e3 * p["y"][show & wall], ".", ms=2.5, color="0.3", label="wall (DBC)")
    t = np.linspace(0, 2 * np.pi, 200)
    for k in range(2):
        ax.plot(1e3 * ((k + 0.5) * D + r * np.cos(t)), 1e3 * (hd - 0.5 * D + r * np.sin(t)), "k-", lw=0.8)
    ax.axhline(1e3 * hd, color="tab:red", lw=0.8, ls="--", label=f"h_d = {1e3 * hd:g} mm (sphere tops)")
    ax.axhline(1e3 * case.datum, color="tab:green", lw=0.8, ls=":", label=f"datum y₀ = h_d − 4 mm")
    ax.axhline(0, color="k", lw=0.6)
    ax.set(xlim=(0, 50), ylim=(-6, 20), aspect="equal", xlabel="x, mm", title=f"bed.section = \"{section}\"" + (" (circles √3/2 D across)" if section == "staggered" else " (circles D across)"))
axes[0].set_ylabel("y above the flume bed, mm")
axes[1].legend(fontsize=7, loc="upper right")
fig.tight_layout()
fig.savefig(out, dpi=120)
print(out)
