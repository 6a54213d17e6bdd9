"""`flumesph report DIR` on a sweep directory: DIR/report/index.html with a link to each
run's report, each summary number against each swept parameter (with its 95 % interval),
simulated against measured U and h_w where the runs have Table 1 values (the column model
beside them), and the runs' profiles and U(t) overlaid."""
from __future__ import annotations

import html
import json
import math
from pathlib import Path

import numpy as np

from .case import Case
from .errors import OutputError
from .measured import read_measured
from .output import write_atomic
from .figures import html_page, matplotlib_pyplot, save_figure
from .report import write_report
from .rundir import read_case, read_csv
from .sweep import Sweep

# (column, label) of the numbers drawn against each swept parameter
METRICS = [
    ("depth_averaged_velocity_ms", "U, m/s"),
    ("water_depth_mm", "h_w, mm"),
    ("velocity_msep_pct", "MSEP against the log law, %"),
    ("fitted_ks_mm", "fitted k_s, mm"),
    ("bed_shear_stress_pa", "τ_b, Pa"),
    ("surface_sigma_mm", "surface σ, mm"),
]
CI = {"depth_averaged_velocity_ms": "depth_averaged_velocity_ci95_ms", "water_depth_mm": "water_depth_ci95_mm"}


def _numeric(values) -> bool:
    try:
        np.asarray(values, dtype=float)
        return True
    except (TypeError, ValueError):
        return False


def _against(df, parameter, plt, path, others=()):
    """Each summary number against `parameter`: one line per combination of the other swept
    parameters `others`, error bars from the 95 % intervals."""
    metrics = [(c, label) for c, label in METRICS if c in df and np.isfinite(df[c].astype(float)).any()]
    if not metrics:
        return None
    numeric = _numeric(df[parameter])
    categories = list(dict.fromkeys(df[parameter].astype(str)))
    others = [o for o in others if o in df and o != parameter]
    groups = list(df.groupby(others, sort=False)) if others else [("", df)]
    cols = min(3, len(metrics))
    rows = math.ceil(len(metrics) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.3 * rows), squeeze=False)
    for ax, (c, label) in zip(axes.flat, metrics):
        for key, g in groups:
            x = g[parameter].astype(float).to_numpy() if numeric else np.array([categories.index(v) for v in g[parameter].astype(str)])
            order = np.argsort(x, kind="stable")
            y = g[c].astype(float).to_numpy()[order]
            err = g[CI[c]].astype(float).to_numpy()[order] if c in CI and CI[c] in g else None
            name = ", ".join(f"{o}={v}" for o, v in zip(others, key if isinstance(key, tuple) else (key,))) if others else "SPH"
            line = ax.errorbar(x[order], y, yerr=err, fmt="o-" if numeric else "o", capsize=3, label=name)
            if c == "depth_averaged_velocity_ms" and "column_velocity_ms" in g:
                ax.plot(x[order], g["column_velocity_ms"].astype(float).to_numpy()[order], "s--", mfc="none", color=line[0].get_color(), label=f"{name}: column model" if others else "column model")
        if c == "depth_averaged_velocity_ms":
            ax.legend(fontsize=6)
        ax.set_ylabel(label)
        ax.set_xlabel(parameter)
        if not numeric:
            ax.set_xticks(range(len(categories)), categories, rotation=45, ha="right", fontsize=7)
    for ax in list(axes.flat)[len(metrics):]:
        ax.axis("off")
    fig.suptitle(f"the runs' numbers against {parameter} (error bars: 95 % intervals)")
    return save_figure(fig, path)


def table1_figure(df, plt, path):
    """Simulated against measured U (95 % intervals, with the column model) and h_w over the
    runs of a sweep table (`sweep.table`) that carry Table 1's values; None without them."""
    if "reference_velocity_ms" not in df or not np.isfinite(df["reference_velocity_ms"].astype(float)).any():
        return None
    fig, axes = plt.subplots(1, 2, figsize=(9, 4))
    pairs = [("reference_velocity_ms", "depth_averaged_velocity_ms", "U, m/s"), ("reference_depth_mm", "water_depth_mm", "h_w, mm")]
    for ax, (ref, sim, label) in zip(axes, pairs):
        if ref not in df or sim not in df:
            ax.axis("off")
            continue
        m, s = df[ref].astype(float).to_numpy(), df[sim].astype(float).to_numpy()
        err = df[CI[sim]].astype(float).to_numpy() if CI[sim] in df else None
        ax.errorbar(m, s, yerr=err, fmt="o", capsize=3, label="SPH (95 % CI)")
        if sim == "depth_averaged_velocity_ms" and "column_velocity_ms" in df:
            ax.plot(m, df["column_velocity_ms"].astype(float).to_numpy(), "s", mfc="none", label="column model")
        for xi, yi, name in zip(m, s, df.index):
            if np.isfinite(xi) and np.isfinite(yi):
                ax.annotate(str(name).replace("condition-", ""), (xi, yi), fontsize=7, xytext=(3, 3), textcoords="offset points")
        ok = np.isfinite(m)
        lo, hi = np.nanmin(m[ok]) * 0.9, np.nanmax(m[ok]) * 1.1
        ax.plot([lo, hi], [lo, hi], "k:", lw=1, label="equal")
        ax.set_xlabel(f"measured {label}")
        ax.set_ylabel(f"simulated {label}")
        ax.legend(fontsize=7)
    fig.suptitle("simulated against measured (Table 1, Table 2)")
    return save_figure(fig, path)


def best_fit(df, plan, parameter: str, by: str = "velocity_msep_pct"):
    """For each base case of the sweep, the value of `parameter` whose run has the least
    `by`, with the base's h_w (m), S₀, Re = U h_w/ν and u* (m/s) (a DataFrame, index: base)."""
    import pandas as pd

    bases = {r.name: r for r in plan.runs}
    rows = []
    for base, group in df[df["status"] == "completed"].groupby("base"):
        group = group[np.isfinite(group[by].astype(float))]
        if group.empty:
            continue
        best = group[by].astype(float).idxmin()
        case = Case.load(bases[best].base)
        h_w = case["domain.depth"] - case.datum
        U = case["reference.mean_velocity"] or float(group.loc[best, "depth_averaged_velocity_ms"])
        rows.append({"base": base, parameter: group.loc[best, parameter], by: group.loc[best, by], "water_depth_m": h_w, "bed_slope": case["domain.slope"],
                     "reynolds": U * h_w / case["fluid.viscosity"], "shear_velocity_ms": case.shear_velocity(h_w)})
    return pd.DataFrame(rows).set_index("base") if rows else None


def _best_fit_figure(fits, parameter, plt, path):
    fig, axes = plt.subplots(1, 4, figsize=(14, 3.6), sharey=True)
    for ax, (col, label) in zip(axes, [("water_depth_m", "h_w, m"), ("bed_slope", "S₀"), ("reynolds", "Re = U h_w/ν"), ("shear_velocity_ms", "u*, m/s")]):
        ax.plot(fits[col], fits[parameter].astype(float), "o")
        for name, row in fits.iterrows():
            ax.annotate(str(name).replace("condition-", ""), (row[col], float(row[parameter])), fontsize=7, xytext=(3, 3), textcoords="offset points")
        ax.set_xlabel(label)
    axes[0].set_ylabel(f"best-fit {parameter}")
    fig.suptitle(f"the {parameter} of least MSEP against the log law, for each base case")
    return save_figure(fig, path)


def _readable(directory: Path, names, name: str, damaged: dict[str, str]):
    """(run, table) for each run whose DIR/run/NAME reads; a damaged one is noted in `damaged`."""
    found = []
    for n in names:
        try:
            t = read_csv(directory / n, name)
        except OutputError as e:
            damaged.setdefault(n, str(e))
            continue
        if t is not None:
            found.append((n, t))
    return found


def _profiles(directory: Path, names, plt, path, measured, damaged: dict[str, str]):
    found = _readable(directory, names, "profiles.csv", damaged)
    if not found:
        return None
    fig, axes = plt.subplots(1, 2, figsize=(9, 4.5), sharey=True)
    for n, p in found:
        line = axes[0].plot(p["u_ms"], 1e3 * p["y_m"], label=n)[0]
        if "column_u_ms" in p:
            axes[0].plot(p["column_u_ms"], 1e3 * p["y_m"], "--", color=line.get_color(), lw=0.8)
        axes[1].plot(p["tau_pa"], 1e3 * p["y_m"], color=line.get_color())
    if measured is not None:  # heights above the datum: drawn at the first run's datum
        datum = read_case(directory / found[0][0]).datum
        axes[0].plot(measured["u_ms"], 1e3 * (measured["y_m"] + datum), "ko", mfc="none", label="measured")
        if "tau_pa" in measured:
            axes[1].plot(measured["tau_pa"], 1e3 * (measured["y_m"] + datum), "ko", mfc="none")
    axes[0].set_xlabel("u, m/s (dashed: column model)")
    axes[0].set_ylabel("y, mm")
    axes[1].set_xlabel("τ, Pa")
    axes[0].legend(fontsize=6)
    fig.suptitle("profiles over the statistics window")
    return save_figure(fig, path)


def _velocity_history(directory: Path, names, plt, path, damaged: dict[str, str]):
    found = _readable(directory, names, "timeseries.csv", damaged)
    if not found:
        return None
    fig, ax = plt.subplots(figsize=(7, 4))
    for n, t in found:
        ax.plot(t["time_s"], t["depth_averaged_velocity_ms"], label=n)
    ax.set_xlabel("t, s")
    ax.set_ylabel("U, m/s")
    ax.legend(fontsize=6)
    ax.set_title("U(t) of each run")
    return save_figure(fig, path)


def _cell(v) -> str:
    if isinstance(v, float):
        return "–" if math.isnan(v) else f"{v:.4g}"
    return html.escape(str(v))


def _explorer(df, parameters) -> str:
    """A plot of any number of the table against any swept parameter (or any other
    number), drawn in the page from the embedded table (SVG, no network)."""
    numeric = [c for c in df.columns if c not in ("status", "error", "directory") and _numeric(df[c]) and np.isfinite(df[c].astype(float)).any()]
    if not numeric:
        return ""
    xs = [p for p in parameters if p in numeric] + [c for c in numeric if c not in parameters]
    data = {c: [None if not np.isfinite(v) else float(v) for v in df[c].astype(float)] for c in numeric}
    data["run"] = [str(i) for i in df.index]
    y0 = "depth_averaged_velocity_ms" if "depth_averaged_velocity_ms" in numeric else numeric[0]
    opts = lambda cols, sel: "".join(f'<option{" selected" if c == sel else ""}>{html.escape(c)}</option>' for c in cols)  # noqa: E731
    return f"""<h2>Any number against any parameter</h2>
<p>y <select id="ey">{opts(numeric, y0)}</select> against x <select id="ex">{opts(xs, xs[0])}</select></p>
<svg id="eplot" width="640" height="380" style="border:1px solid #ccc"></svg>
<script>
const D = {json.dumps(data)};
function draw() {{
  const xk = document.getElementById("ex").value, yk = document.getElementById("ey").value;
  const svg = document.getElementById("eplot"), W = 640, H = 380, m = 60;
  const pts = D.run.map((r, i) => [D[xk][i], D[yk][i], r]).filter(p => p[0] !== null && p[1] !== null);
  svg.innerHTML = "";
  if (!pts.length) return;
  const lo = a => Math.min(...a), hi = a => Math.max(...a);
  let [x0, x1] = [lo(pts.map(p => p[0])), hi(pts.map(p => p[0]))], [y0, y1] = [lo(pts.map(p => p[1])), hi(pts.map(p => p[1]))];
  if (x0 === x1) {{ x0 -= 1; x1 += 1; }} if (y0 === y1) {{ y0 -= 1; y1 += 1; }}
  const X = v => m + (v - x0) / (x1 - x0) * (W - 2 * m), Y = v => H - m - (v - y0) / (y1 - y0) * (H - 2 * m);
  const ns = "http://www.w3.org/2000/svg", el = (t, a, txt) => {{ const e = document.createElementNS(ns, t); for (const k in a) e.setAttribute(k, a[k]); if (txt !== undefined) e.textContent = txt; svg.appendChild(e); return e; }};
  el("line", {{x1: m, y1: H - m, x2: W - m, y2: H - m, stroke: "black"}}); el("line", {{x1: m, y1: m, x2: m, y2: H - m, stroke: "black"}});
  for (const [v, f] of [[x0, 0], [x1, 1]]) el("text", {{x: X(v), y: H - m + 16, "text-anchor": "middle", "font-size": 11}}, v.toPrecision(4));
  for (const v of [y0, y1]) el("text", {{x: m - 4, y: Y(v) + 4, "text-anchor": "end", "font-size": 11}}, v.toPrecision(4));
  el("text", {{x: W / 2, y: H - 15, "text-anchor": "middle", "font-size": 12}}, xk); el("text", {{x: 14, y: H / 2, "font-size": 12, transform: `rotate(-90 14 ${{H / 2}})`, "text-anchor": "middle"}}, yk);
  for (const [x, y, r] of pts) {{ const c = el("circle", {{cx: X(x), cy: Y(y), r: 4, fill: "steelblue"}}); el("title", {{}}, r); c.appendChild(svg.lastChild); }}
}}
document.getElementById("ex").onchange = draw; document.getElementById("ey").onchange = draw; draw();
</script>"""


def write_sweep_report(directory: str | Path, measured: str | Path | None = None) -> Path:
    """DIR/report/index.html of a sweep directory (and each completed run's own report);
    with `measured`, each run's MSEP against that profile as a column, and its points on the
    profiles."""
    directory = Path(directory)
    if not (directory / "sweep.csv").exists():
        raise OutputError(f"{directory} is not a sweep directory (no sweep.csv)")
    df = read_csv(directory, "sweep.csv", columns=("run", "status"), text_columns=None).set_index("run")
    plan = Sweep.read_plan(directory)
    data = read_measured(measured) if measured is not None else None
    out = directory / "report"
    out.mkdir(exist_ok=True)
    plt = matplotlib_pyplot()
    links = {}
    damaged: dict[str, str] = {}  # run: why its report or part of the figures left it out
    for name in df.index:
        if df.loc[name, "status"] == "completed" and (directory / name / "summary.json").exists():
            with_profile = data is not None and (directory / name / "profiles.csv").exists()
            try:
                links[name] = write_report(directory / name, measured=measured if with_profile else None).relative_to(directory)
            except OutputError as e:
                damaged[name] = str(e)
                continue
            if with_profile:
                df.loc[name, "measured_msep_pct"] = json.loads((directory / name / "report" / "measured.json").read_text())["velocity_msep_pct"]
    figures = []
    for i, p in enumerate(plan.parameters):
        if p in df:
            figures.append(_against(df, p, plt, out / f"against_{i}.png", others=plan.parameters))
    figures.append(table1_figure(df, plt, out / "measured.png"))
    others = [p for p in plan.parameters if p != "base" and p in df and _numeric(df[p])]
    fits_html = ""
    if "base" in plan.parameters and len(others) == 1 and "velocity_msep_pct" in df:
        fits = best_fit(df, plan, others[0])
        if fits is not None:
            fits.to_csv(out / "best_fit.csv")
            figures.append(_best_fit_figure(fits, others[0], plt, out / "best_fit.png"))
            fits_html = "<h2>Best fit of each base case</h2><p>The " + html.escape(others[0]) + " whose run has the least MSEP against the log law (<a href=\"best_fit.csv\">best_fit.csv</a>): " + ", ".join(f"{html.escape(str(b))}: {_cell(r[others[0]])}" for b, r in fits.iterrows()) + ".</p>"

    done = [n for n in df.index if df.loc[n, "status"] == "completed"]
    figures.append(_profiles(directory, done, plt, out / "profiles.png", data, damaged))
    figures.append(_velocity_history(directory, list(df.index), plt, out / "velocity_history.png", damaged))
    left_out = "".join(f'<p class="warning">Left out of this report: {html.escape(n)}: {html.escape(why)}</p>' for n, why in damaged.items())
    columns = ["status", *[p for p in plan.parameters if p in df], *[c for c in ("depth_averaged_velocity_ms", "depth_averaged_velocity_ci95_ms", "column_velocity_ms", "velocity_error_pct", "column_velocity_error_pct", "water_depth_mm", "velocity_msep_pct", "measured_msep_pct", "expected_soonest_wall_time_s", "expected_wall_time_s", "wall_time_s", "error") if c in df]]
    head = "".join(f"<th>{html.escape(c)}</th>" for c in ["run", *columns])
    body = []
    for name, row in df.iterrows():
        link = f'<a href="../{links[name]}">{html.escape(name)}</a>' if name in links else html.escape(name)
        body.append("<tr><td>" + link + "</td>" + "".join(f"<td>{_cell(row[c])}</td>" for c in columns) + "</tr>")
    counts = df["status"].value_counts().to_dict()
    explorer = _explorer(df, [p for p in plan.parameters if p in df])
    imgs = "\n".join(f'<figure><img src="{p.name}" alt="{p.name}"><figcaption>{p.name}</figcaption></figure>' for p in figures if p is not None)
    page = html_page(f"flumesph sweep: {plan.name}", f"""{left_out}
<p>{html.escape(plan.description)}</p>
<p>{len(df)} runs: {', '.join(f'{v} {html.escape(str(k))}' for k, v in counts.items())}. Swept: {html.escape(', '.join(plan.parameters) or '–')}. All numbers: <a href="../sweep.csv">sweep.csv</a>, <a href="../sweep.nc">sweep.nc</a>.</p>
<table><tr>{head}</tr>
{''.join(body)}
</table>
{fits_html}
{explorer}
<h2>Figures</h2>
{imgs}
""", width=1200, image_width=560)
    path = out / "index.html"
    write_atomic(path, page)
    return path
