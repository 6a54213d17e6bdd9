"""docs/figures/bed_models.png: the surface σ and U of the runs over the drag model and the
resolved bed against the paper's Table 2 (measured, and its SPH) and Table 1, by condition
(docs/research.md, "The resolved bed"):

    python tools/bed_models_figure.py docs/figures/bed_models.png reference-runs/defaults/condition-{1,2,5,8} \\
        reference-runs/defaults/condition-{1,2,5,8}-resolved-smag ...

Each run is a marker at its condition, one series per bed model, closure and Δx (and late
window, from 20 s on), open where its window fails the steady test. Runs not finished are left out (named on stderr).
"""
import sys
from pathlib import Path

from flumesph.presets import TABLE2
from flumesph.report import Run, matplotlib_pyplot
from flumesph.validation import bed_model_row

# windows starting this late are series of their own (the runs carried on to 45 s)
LATE_S = 20.0
path, dirs = Path(sys.argv[1]), sys.argv[2:]
series: dict[str, list[tuple[int, float, float, bool]]] = {}
for d in dirs:
    run = Run(Path(d))
    if run.summary.get("status") != "completed":
        print(f"{d}: not finished ({run.summary.get('status')}), left out", file=sys.stderr)
        continue
    r = bed_model_row(d)
    n = int(r["case"].rsplit("-", 1)[1])
    label = f"{r['bed'].split(' ')[0]}, {r['turbulence']}, Δx {r['dx_mm']:g} mm"
    if r["window_s"] and r["window_s"][0] >= LATE_S:  # a run carried on past the usual window
        label += f", window {r['window_s'][0]:g}-{r['window_s'][1]:.0f} s"
    series.setdefault(label, []).append((n, r["sph_sigma_mm"], r["sph_u_error_pct"], bool(r["window_steady"])))

plt = matplotlib_pyplot()
fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
conds = sorted(TABLE2)
measured = [float(TABLE2[n]["measured_sigma_mm"]) for n in conds]
a.fill_between(conds, [0.7 * m for m in measured], [1.3 * m for m in measured], color="0.9", label="±30 % (issue 28's target)")
a.plot(conds, measured, "ko-", label="measured (Table 2)")
a.plot(conds, [float(TABLE2[n]["paper_sph_sigma_mm"]) for n in conds], "ks--", mfc="none", label="paper's SPH (Table 2)")
for (label, pts), m in zip(sorted(series.items()), "o^vD<>"):
    pts.sort()
    for ax, k in ((a, 1), (b, 2)):
        line, = ax.plot([p[0] for p in pts], [p[k] for p in pts], m + "-", label=label)
        for p in pts:  # open where the window fails the steady test (U still rising or falling)
            if not p[3]:
                ax.plot(p[0], p[k], m, color=line.get_color(), mfc="white")
a.set(xlabel="condition", ylabel="σ of the water surface, mm", yscale="log", title="surface fluctuation")
b.axhspan(-6, 6, color="0.9", label="±6 % (issue 28's target)")
b.axhline(0, color="k", lw=0.8)
b.set(xlabel="condition", ylabel="U against Table 1, %", title="depth-averaged velocity (open: window not steady)")
for ax in (a, b):
    ax.set_xticks(conds)
    ax.legend(fontsize=7)
fig.tight_layout()
fig.savefig(path, dpi=110)
print(f"wrote {path}")
