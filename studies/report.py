#!/usr/bin/env python3
"""Self-contained HTML report of a paired particle/continuum study.

Usage: report.py DIR

DIR is a study directory (study.h5 and summary.json written by
`granscale study`, docs/outputs.md) or a homogeneous particle run (then the
short report of report_homogeneous.py is written).  Writes DIR/report.html
with the figures embedded as PNG, the parameters, the tables and a verdict per
quantity, and DIR/../index.html over every report next to it.
"""
import base64
import html
import io
import json
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

COLOURS = ["tab:red", "tab:blue", "tab:green", "tab:purple", "tab:orange", "tab:brown"]


def figure_png(fig):
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=100, bbox_inches="tight")
    plt.close(fig)
    return base64.b64encode(buffer.getvalue()).decode("ascii")


def img(fig, caption):
    return (f'<figure><img src="data:image/png;base64,{figure_png(fig)}">'
            f"<figcaption>{html.escape(caption)}</figcaption></figure>")


def fmt(x, digits=4):
    if x is None:
        return "n/a"
    if isinstance(x, dict):
        return f"{fmt(x.get('value'), digits)} ± {fmt(x.get('error'), 2)}"
    if isinstance(x, float):
        return f"{x:.{digits}g}"
    return html.escape(str(x))


def text(value):
    return value.decode() if isinstance(value, bytes) else str(value)


def models(h5):
    return [name for name in h5["continuum"]] if "continuum" in h5 else []


def compared_top(h5):
    """Largest height of the compared points (all points if none is compared)."""
    p = h5["particles"]
    y, used = p["y"][:], p["compared"][:] > 0
    return y[used].max() if used.any() else y.max()


def band(ax, y, mean, error, label, colour="k"):
    ok = np.isfinite(mean) & np.isfinite(error)
    ax.plot(y[ok], mean[ok], color=colour, lw=1.2, label=label)
    ax.fill_between(y[ok], (mean - error)[ok], (mean + error)[ok], color=colour, alpha=0.25, lw=0)


def shade_knudsen_bands(ax, h5):
    """Shade the heights whose local Knudsen number (particle data) is transitional (light) or kinetic."""
    p = h5["particles"]
    if "knudsen" not in p:
        return
    y, kn = p["y"][:], p["knudsen"][:]
    edges = np.concatenate(([y[0]], 0.5 * (y[1:] + y[:-1]), [y[-1]]))
    for lo, hi, grey in ((0.1, 1.0, "0.93"), (1.0, np.inf, "0.82")):
        inside = np.concatenate(([False], np.isfinite(kn) & (kn >= lo) & (kn < hi), [False]))
        # one span per run of consecutive points in the band
        starts = np.flatnonzero(inside[1:] & ~inside[:-1])
        ends = np.flatnonzero(~inside[1:] & inside[:-1])
        for a, b in zip(starts, ends):
            ax.axvspan(edges[a], edges[b], color=grey, lw=0, zorder=0)


def profile_figures(h5, summary, channel):
    p = h5["particles"]
    y = p["y"][:]
    hi = compared_top(h5)
    quantities = [("density", "n sigma^d"), ("temperature", "T / epsilon"),
                  ("pressure", "p sigma^d / epsilon (kinetic + collisional)")]
    if channel:
        quantities.append(("velocity", "u_x tau / sigma"))
    fig, axes = plt.subplots(1, len(quantities), figsize=(4.2 * len(quantities), 4.0))
    for ax, (q, label) in zip(axes, quantities):
        band(ax, y, p[q][:], p[q + "_error"][:], "particles (w = %g)" % summary["comparison_width"])
        for k, name in enumerate(models(h5)):
            g = h5["continuum"][name]
            if "smoothed" not in g:
                continue
            c = COLOURS[k % len(COLOURS)]
            ax.plot(y, g["smoothed"][q][:], color=c, lw=1.0, label=name + " (smoothed)")
            ax.plot(g["y"][:], g[q][:], color=c, lw=0.8, ls=":", label=None)
        shade_knudsen_bands(ax, h5)
        ax.set_xlim(0, hi * 1.05)
        ax.set_xlabel("y / sigma")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    return img(fig, "Profiles: particle data coarse-grained at the comparison width (band: one standard "
                    "error over the replicas), continuum smoothed with the same kernel (solid) and raw "
                    "(dotted). Background: white where the particles' local Knudsen number is below 0.1 "
                    "(the hydrodynamic band, where the verdicts come from), light grey from 0.1 to 1, "
                    "grey above 1.")


def z_figure(h5, summary, channel):
    p = h5["particles"]
    y = p["y"][:]
    quantities = ["density", "temperature", "pressure"] + (["velocity"] if channel else [])
    fig, axes = plt.subplots(1, len(quantities), figsize=(4.2 * len(quantities), 3.4), sharey=True)
    t = summary["threshold"]
    for ax, q in zip(axes, quantities):
        for k, name in enumerate(models(h5)):
            g = h5["continuum"][name]
            if "z" in g and q in g["z"]:
                ax.plot(y, g["z"][q][:], color=COLOURS[k % len(COLOURS)], lw=0.9, label=name)
        ax.axhspan(-t, t, color="0.85")
        ax.set_title(q)
        ax.set_xlabel("y / sigma")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("(continuum - particles) / standard error")
    axes[0].set_yscale("symlog", linthresh=t)
    axes[0].legend(fontsize=7)
    return img(fig, f"Discrepancy in standard errors; grey: within ±{t:g}. Points outside the band "
                    "form the failing regions of the table.")


def knudsen_figure(h5):
    p = h5["particles"]
    y = p["y"][:]
    used = p["compared"][:] > 0
    fig, ax = plt.subplots(figsize=(5.5, 3.6))
    kn = p["knudsen"][:]
    ax.semilogy(y[used], kn[used], "k-", lw=1.2, label="particles")
    for k, name in enumerate(models(h5)):
        g = h5["continuum"][name]
        if "knudsen" in g:
            ax.semilogy(g["y"][:], g["knudsen"][:], color=COLOURS[k % len(COLOURS)], lw=0.8, label=name)
    ax.axhline(0.1, color="0.5", ls="--", lw=0.8)
    ax.set_xlabel("y / sigma")
    ax.set_ylabel("Kn = lambda / l")
    ax.set_xlim(0, compared_top(h5) * 1.05)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    return img(fig, "Local Knudsen number: Enskog mean free path over the shortest gradient length "
                    "(n, T, and sqrt(T)/|u'| in a channel). Within about two kernel widths of a wall the "
                    "coarse-grained gradients include the wall's cut of the kernel.")


def temperature_density_figure(h5):
    p = h5["particles"]
    used = p["compared"][:] > 0
    y = p["y"][:]
    n, t = p["density"][:], p["temperature"][:]
    fig, ax = plt.subplots(figsize=(5.5, 4))
    top = np.argmax(np.where(used, n, -1))
    below, above = used & (np.arange(len(y)) <= top), used & (np.arange(len(y)) >= top)
    ax.loglog(n[below], t[below], "k-", lw=1.4, label="particles, below the density maximum")
    ax.loglog(n[above], t[above], "k--", lw=1.2, label="particles, above it")
    for k, name in enumerate(models(h5)):
        g = h5["continuum"][name]
        if "smoothed" in g:
            ax.loglog(g["smoothed"]["density"][:][used], g["smoothed"]["temperature"][:][used],
                      color=COLOURS[k % len(COLOURS)], lw=0.8, label=name)
    if used.any():
        ax.set_xlim(n[used].min() / 3, n[used].max() * 1.5)
    ax.set_xlabel("n sigma^d")
    ax.set_ylabel("T / epsilon")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    return img(fig, "Local temperature against local density (the comparison width), the bed's T_g(n): "
                    "a local equation of state would make the two branches coincide.")


def gaussian_figure(h5, summary):
    p = h5["particles"]
    y = p["profile_y"][:]
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.6))
    band(axes[0], y, p["sonine_a2"][:], p["sonine_a2_error"][:], "particles")
    axes[0].axhline(0, color="k", ls=":", lw=0.8, label="Jenkins-Richman (Gaussian)")
    for k, (name, m) in enumerate(summary["continuum"].items()):
        if name.startswith("sonine") and not name.endswith("_measured"):
            axes[0].axhline(m["sonine_a2"], color=COLOURS[k % len(COLOURS)], ls="--", lw=0.8,
                            label=f"{name}: a2 = {m['sonine_a2']:.3g}")
    axes[0].set_ylabel("a2 per slab")
    band(axes[1], y, p["flatness_x"][:], p["flatness_x_error"][:], "particles")
    axes[1].axhline(3, color="k", ls=":", lw=0.8, label="Gaussian: 3")
    axes[1].set_ylabel("flatness of v_x per slab")
    top = compared_top(h5)
    for ax in axes:
        ax.set_xlabel("y / sigma")
        ax.set_xlim(0, top * 1.05)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    return img(fig, "Non-Gaussianity per slab (profile bins): a2 = d<w^4>/((d+2)<w^2>^2) - 1 of the "
                    "peculiar velocities and the flatness of v_x, against the closures' assumptions.")


def resolution_figure(h5, summary):
    r = h5["resolution"]
    w = r["widths"][:]
    fig, axes = plt.subplots(1, 3, figsize=(12.5, 3.6))
    axes[0].errorbar(w, r["pressure"][:], r["pressure_error"][:], fmt="ko-", ms=4, label="particles")
    for k, name in enumerate(models(h5)):
        g = h5["continuum"][name]
        if "resolution" in g:
            c = COLOURS[k % len(COLOURS)]
            axes[0].plot(w, g["resolution"]["pressure"][:], color=c, lw=1.0, label=name + " (smoothed)")
            axes[0].axhline(g.attrs["pressure_at_reference"], color=c, ls=":", lw=0.8)
    axes[0].set_ylabel("p sigma^d / epsilon at y_ref")
    axes[1].errorbar(w, r["density"][:], r["density_error"][:], fmt="ko-", ms=4)
    axes[1].set_ylabel("n sigma^d at y_ref")
    axes[2].errorbar(w, r["temperature"][:], r["temperature_error"][:], fmt="ko-", ms=4)
    axes[2].set_ylabel("T / epsilon at y_ref")
    for ax in axes:
        ax.set_xscale("log")
        ax.set_xlabel("coarse-graining width w / sigma")
        ax.grid(alpha=0.3, which="both")
    axes[0].legend(fontsize=7)
    return img(fig, f"Pressure, density and temperature against the coarse-graining width at the centre of "
                    f"mass y_ref = {r.attrs['y_reference']:.3g}; continuum at the same resolution (solid) "
                    f"and raw (dotted).")


def work_precision_figure(h5, summary):
    wp = h5["work_precision"]
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.loglog(wp["particle_seconds"][:], wp["particle_error"][:], "ko-", ms=4,
              label="particles: statistical error (1, 2, ... replicas)")
    if "continuum_seconds" in wp and len(wp["continuum_seconds"]):
        ax.loglog(wp["continuum_seconds"][:], np.maximum(wp["continuum_error"][:], 1e-16), "s-",
                  color="tab:blue", ms=4, label=f"continuum ({text(wp.attrs['closure'])}): discretisation error")
    if "model_error" in wp.attrs:
        me, mr = wp.attrs["model_error"], wp.attrs["model_error_resolution"]
        ax.axhspan(max(me - mr, 1e-16), me + mr, color="tab:red", alpha=0.2)
        ax.axhline(me, color="tab:red", lw=1.0, label="continuum model error (vs particles)")
    ax.set_xlabel("CPU seconds")
    ax.set_ylabel("rms relative error of T(y)")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    return img(fig, "Run time against error for the temperature profile. The continuum is worth using "
                    "where its discretisation error and its model error both lie below the error the "
                    "particles reach in the same time; the red band is the model error with the particle "
                    "data's own resolution.")


KNUDSEN_BANDS = [("hydrodynamic", "Kn < 0.1"), ("transitional", "0.1 ≤ Kn < 1"), ("kinetic", "Kn ≥ 1")]
# the profile comparisons also have the hydrodynamic band outside the wall layers
BANDS = KNUDSEN_BANDS[:1] + [("hydrodynamic_outside_wall_layers", "Kn < 0.1 outside the wall layers")] + KNUDSEN_BANDS[1:]


def band_cell(d):
    if d is None or d["compared_points"] == 0:
        return "<td>-</td>"
    cls = "pass" if d["verdict"] == "agrees" else "fail"
    return (f"<td class={cls}>{100 * d['rms_relative_difference']:.2f} % ± {100 * d['rms_relative_error']:.2f} % "
            f"({d['compared_points']} pts, {100 * d['failing_fraction']:.0f} % failing, max |z| "
            f"{fmt(d['max_abs_z'], 3)})</td>")


def verdict_table(summary):
    rows = []
    for name, m in summary["continuum"].items():
        if not m.get("converged"):
            rows.append(f"<tr><td>{html.escape(name)}</td><td colspan=8 class=fail>did not converge: "
                        f"{html.escape(m.get('message', ''))}</td></tr>")
            continue
        for q, d in m["quantities"].items():
            regions = ", ".join(
                f"[{a:.3g}, {b:.3g}] (Kn {fmt(k0, 2)}..{fmt(k1, 2)})"
                for a, b, k0, k1 in zip(d["failing_from"], d["failing_to"], d["failing_knudsen_min"],
                                        d["failing_knudsen_max"]))
            cls = "pass" if d["verdict"] == "agrees" else "fail"
            bands = d.get("bands", {})
            rows.append(
                f"<tr><td>{html.escape(name)}</td><td>{q}</td><td class={cls}>{d['verdict']}</td>"
                + "".join(band_cell(bands.get(k)) for k, _ in BANDS)
                + f"<td>{100 * d['rms_relative_difference']:.2f} % ± {100 * d['rms_relative_error']:.2f} % "
                f"({d['compared_points']} pts, {d.get('verdict_all_points', d['verdict'])})</td>"
                f"<td>{regions or '-'}</td></tr>")
    return ("<table><tr><th>closure</th><th>quantity</th><th>verdict (Kn &lt; 0.1)</th>"
            + "".join(f"<th>rms relative difference, {html.escape(label)}</th>" for _, label in BANDS)
            + "<th>all compared points</th><th>failing regions y (local Knudsen number)</th></tr>"
            + "".join(rows) + "</table>")


def closest_in_hydrodynamic_band(summary, layer_edges=False):
    """(closure, mean rms over its quantities in the Kn < 0.1 band, quantities) of the closest closure:
    among the runs posed between the walls (the headline), or among the bulk runs between the layer edges."""
    best = None
    for name, m in summary.get("continuum", {}).items():
        if not m.get("converged") or (m.get("boundary_data") == "layer_edges") != layer_edges:
            continue
        values = [d["bands"]["hydrodynamic"]["rms_relative_difference"] for d in m["quantities"].values()
                  if "bands" in d and d["bands"]["hydrodynamic"]["compared_points"] > 0]
        if values and (best is None or np.mean(values) < best[1]):
            best = (name, float(np.mean(values)), len(values))
    return best


def verdict_sentence(summary):
    best = closest_in_hydrodynamic_band(summary)
    if best is None:
        return "No closure could be compared in the hydrodynamic band (local Kn < 0.1)."
    name, rms, count = best
    m = summary["continuum"][name]
    agrees = [q for q, d in m["quantities"].items() if d["verdict"] == "agrees"]
    text = (f"In the hydrodynamic band (local Kn < 0.1) {name} comes closest: mean rms relative difference "
            f"{100 * rms:.1f} % over {count} quantities; it agrees within the errors in "
            f"{', '.join(agrees) if agrees else 'none of them'}.")
    bulk = closest_in_hydrodynamic_band(summary, layer_edges=True)
    if bulk is not None:
        name, rms, count = bulk
        m = summary["continuum"][name]
        e = m["layer_edges"]
        agrees = [q for q, d in m["quantities"].items() if d["verdict"] == "agrees"]
        text += (f" The bulk alone (no wall law: posed between y = {e['bottom']:.3g} and {e['top']:.3g} with the "
                 f"particles' temperatures held there), closest {name}: {100 * rms:.1f} % mean rms; it agrees in "
                 f"{', '.join(agrees) if agrees else 'none of them'}.")
    return text


LOCAL_TESTS = [("fourier", "heat flux / Fourier (-kappa T' - mu n')"),
               ("cooling", "dissipation / cooling term (d/2) n T zeta"),
               ("equation_of_state", "pressure / p(n, T)"),
               ("newton", "shear stress / Newton (-eta u')")]


def local_tests_section(h5, summary):
    """The local constitutive tests: ratio profiles and the band factors (docs/models.md)."""
    tests = summary.get("local_tests")
    if not tests or "local" not in h5:
        return ""
    present = [(t, label) for t, label in LOCAL_TESTS if any(t in v for v in tests.values())]
    y = h5["particles"]["y"][:]
    used = h5["particles"]["compared"][:] > 0
    fig, axes = plt.subplots(1, len(present), figsize=(4.2 * len(present), 3.6))
    axes = np.atleast_1d(axes)
    for ax, (t, label) in zip(axes, present):
        shade_knudsen_bands(ax, h5)
        for k, name in enumerate(tests):
            g = h5["local"][name]
            if t not in g:
                continue
            r, e = g[t][:], g[t + "_error"][:]
            ok = used & np.isfinite(r)
            c = COLOURS[k % len(COLOURS)]
            ax.plot(y[ok], r[ok], color=c, lw=1.0, label=name)
            good = ok & np.isfinite(e)
            ax.fill_between(y[good], (r - e)[good], (r + e)[good], color=c, alpha=0.2, lw=0)
        ax.axhline(1.0, color="k", lw=0.8)
        ax.set_ylim(0, 3)
        ax.set_xlim(0, compared_top(h5) * 1.05)
        ax.set_title(label, fontsize=9)
        ax.set_xlabel("y / sigma")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("particles / closure at the particles' state")
    axes[0].legend(fontsize=7)
    rows = []
    for name, closure in tests.items():
        for t, label in present:
            if t not in closure:
                continue
            d = closure[t]
            cells = []
            for band, _ in KNUDSEN_BANDS:
                b = d["bands"][band]
                cls = "pass" if b["verdict"] == "agrees" else ("fail" if b["verdict"] == "fails" else "")
                cells.append(f"<td class='{cls}'>{fmt(b['factor'], 4)} ± {fmt(b['factor_error'], 2)} "
                             f"({b['compared_points']} pts)</td>")
            rows.append(f"<tr><td>{html.escape(name)}</td><td>{html.escape(label)}</td>" + "".join(cells) + "</tr>")
    table = ("<table><tr><th>closure</th><th>test</th>"
             + "".join(f"<th>factor, {html.escape(label)}</th>" for _, label in KNUDSEN_BANDS)
             + "</tr>" + "".join(rows) + "</table>")
    threshold = next(iter(next(iter(tests.values())).values())).get("threshold")
    return ("<h2>Which term fails: local constitutive tests</h2>"
            "<p>Each closure evaluated at the particles' own local n, T (u) and their gradients, against what "
            "the particles carry: the heat flux from the energy balance (floor input minus the integrated "
            "collisional dissipation, plus the viscous heating), the dissipation density, the pressure and "
            "the shear stress. The factor is the least-squares ratio particles / closure over a band's "
            "compared points, per replica, with the replicas' scatter as error; it agrees with 1 within "
            f"Student's threshold ({fmt(threshold, 3)} errors for these replicas).</p>"
            + img(fig, "Ratio particles / closure at every compared point (band: the replicas' scatter); "
                       "shading as in the profiles.") + table)


def walls_table(summary):
    pw = summary["particle_walls"]
    keys = [k for k in ["floor_energy_flux", "floor_fluctuation_energy_flux", "lid_energy_flux",
                        "wall_shear_traction", "floor_pressure", "floor_temperature",
                        "floor_temperature_jump",
                        "floor_density", "slip_velocity", "mean_flow_velocity"] if k in pw]
    head = "<tr><th>quantity</th><th>particles</th>" + "".join(
        f"<th>{html.escape(n)}</th>" for n in summary["continuum"]) + "</tr>"
    rows = []
    for k in keys:
        cells = "".join(f"<td>{fmt(m.get('walls', {}).get(k))}</td>" for m in summary["continuum"].values())
        rows.append(f"<tr><td>{k}</td><td>{fmt(pw[k])}</td>{cells}</tr>")
    for level, law in pw.get("law_at_particle_state", {}).items():
        for k, v in law.items():
            rows.append(f"<tr><td>{k}: {level} law at the particles' state</td><td>{fmt(v)}</td>"
                        + "<td></td>" * len(summary["continuum"]) + "</tr>")
    return "<table>" + head + "".join(rows) + "</table>"


STYLE = """<style>body{font-family:sans-serif;max-width:1300px;margin:auto;padding:1em}
table{border-collapse:collapse;margin:0.5em 0;font-size:0.9em}td,th{border:1px solid #bbb;padding:3px 7px;
text-align:left}th{background:#eee}.pass{background:#d9f2d9}.fail{background:#f7d4d4}figure{margin:1em 0}
figcaption{font-size:0.85em;color:#444;max-width:1000px}pre{background:#f6f6f6;padding:0.5em;font-size:0.8em;
max-height:25em;overflow:auto}</style>"""


def read_parameters(directory):
    path = os.path.join(directory, "parameters.prm")
    if not os.path.exists(path):
        return ""
    with open(path) as f:
        return f.read()


def provenance_footer(directory):
    """The footer that says where a report's data come from: the provenance of its summary.json."""
    try:
        with open(os.path.join(directory, "summary.json")) as f:
            p = json.load(f).get("provenance", {})
    except (OSError, ValueError):
        p = {}
    if not p:
        return "<footer><p>Provenance: not recorded in summary.json.</p></footer>"
    return ("<footer><hr><p>Data from granscale {} (commit <code>{}</code>, {} build), run {}: <code>{}</code>. "
            "Reduced units: lengths in sigma, masses in m, energies and temperatures in epsilon (k_B = 1), times "
            "in tau = sigma sqrt(m / epsilon) (docs/outputs.md, Units).</p></footer>").format(
        *(html.escape(str(p.get(k, "?"))) for k in ("version", "commit", "build_type", "date", "command_line")))


def write_page(directory, title, parts):
    with open(os.path.join(directory, "report.html"), "w") as f:
        f.write(f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>{html.escape(title)}</title>{STYLE}"
                "</head><body>" + "\n".join(parts) + provenance_footer(directory) + "</body></html>")


def study_report(directory):
    with open(os.path.join(directory, "summary.json")) as f:
        summary = json.load(f)
    if summary["study"] == "sweep":
        sweep_report(directory, summary)
        return
    if summary["study"] == "regime_map":
        regime_report(directory, summary)
        return
    if summary["study"] == "hcs_instability":
        hcs_report(directory, summary)
        return
    if summary["study"] == "vibrated_bed_2d":
        bed_2d_report(directory, summary)
        return
    channel = summary["study"] == "inclined_channel"
    params = read_parameters(directory)
    with h5py.File(os.path.join(directory, "study.h5"), "r") as h5:
        parts = [
            f"<h1>granscale study: {html.escape(summary['study'])}</h1>",
            f"<p>{summary['replicas']} particle replicas, N = {summary['N']}, r = {summary['restitution']:g}, "
            f"{summary['particle_collisions']:.3g} collisions in {summary['particle_wall_seconds']:.3g} CPU s; "
            f"comparison at the {html.escape(summary['kernel'])} width w = {summary['comparison_width']:g}; "
            f"a point fails beyond {summary['threshold']:g} standard errors.</p>",
            f"<p><b>{html.escape(verdict_sentence(summary))}</b></p>",
            "<h2>Verdicts</h2>",
            "<p>The verdict of a quantity is that of the points whose local Knudsen number (particle data, "
            "docs/models.md) is below 0.1; the other bands are shown beside it.</p>", verdict_table(summary),
            "<h2>Profiles</h2>", profile_figures(h5, summary, channel), z_figure(h5, summary, channel),
            knudsen_figure(h5), temperature_density_figure(h5),
            "<h3>Temperature minimum</h3>",
            temperature_minimum_table([("this study", summary.get("particle_temperature_minimum"),
                                        {c: m.get("temperature_minimum") for c, m in summary["continuum"].items()})],
                                      list(summary["continuum"])),
            local_tests_section(h5, summary),
            "<h2>Walls</h2><p>Particle measurements per unit width (errors over the replicas) against each "
            "continuum solution; <i>_measured</i> solutions take the measured floor energy flux as boundary "
            "data; <i>_layer_edges</i> solutions are the bulk alone, between heights inside the walls' layers "
            "where the particles' temperatures are held, and have no wall of their own. The rows <i>law at the particles' state</i> are the wall law, at each level, evaluated at the "
            "particles' own state at the wall (the wall's measured normal stress, T and the slip at the first "
            "or last compared point): held against the measured flux above them, they test the law alone, free "
            "of the continuum's state.</p>", walls_table(summary),
            "<h2>Non-Gaussianity</h2>",
            f"<p>Pooled a2 of the bed: {fmt(summary['particle_sonine_a2'])}.</p>", gaussian_figure(h5, summary),
            "<h2>Pressure against resolution</h2>", resolution_figure(h5, summary),
            "<h2>Run time against error</h2>", work_precision_figure(h5, summary),
            "<h2>Parameters</h2><pre>" + html.escape(params) + "</pre>",
        ]
    write_page(directory, "granscale study " + summary["study"], parts)


def parting_cell(k, field, runs):
    """A pairing's parting time of one field: mean, standard error, and how many of the runs parted."""
    return (f"{fmt(k['parting_time_' + field], 3)} &plusmn; {fmt(k['parting_time_' + field + '_error'], 2)}"
            f" ({k['parting_time_' + field + '_runs']} of {runs})")


def bed_2d_report(directory, summary):
    """The vibrated bed in two dimensions (app/study_bed_2d.h)."""
    params = read_parameters(directory)
    widths = list(summary["per_width"].values())
    rows = []
    for w in widths:
        rows.append(
            f"<tr><td>{w['width']:g}</td>"
            f"<td>{fmt(w['particle_roll_amplitude'], 3)} &plusmn; {fmt(w['particle_roll_amplitude_error'], 2)}"
            f" (m = {w['particle_roll_mode']}, y = {w['particle_roll_height']:g})</td>"
            f"<td>{fmt(w['particle_roll_correlation_time'], 3)} &plusmn; "
            f"{fmt(w['particle_roll_correlation_time_error'], 2)}</td>"
            f"<td>{fmt(w['continuum_roll_amplitude'], 3)} (m = {w['continuum_roll_mode']}, "
            f"y = {w['continuum_roll_height']:g})</td>"
            f"<td>{fmt(w['continuum_roll_growth_rate'], 3)}</td>"
            f"<td>{fmt(w['continuum_final_time'], 5)}: {html.escape(w['continuum_message'])}</td></tr>")
    rolls = ("<table><tr><th>width</th><th>particles: roll amplitude &plusmn; standard error (mode, height)</th>"
             "<th>particles: its lifetime (time correlation 1/e)</th>"
             "<th>2D continuum at its last output (mode, height)</th><th>continuum growth rate</th>"
             "<th>continuum end</th></tr>" + "".join(rows) + "</table>")
    prow = []
    for w in widths:
        for kn in ("hydrodynamic", "transitional", "kinetic", "all"):
            d = w["profiles_" + kn]
            prow.append(f"<tr><td>{w['width']:g}</td><td>{kn}</td><td>{d['points']}</td>"
                        f"<td>{fmt(d['rms_n_2d'], 3)}</td><td>{fmt(d['rms_n_1d'], 3)}</td>"
                        f"<td>{fmt(d['rms_T_2d'], 3)}</td><td>{fmt(d['rms_T_1d'], 3)}</td></tr>")
    profiles = ("<table><tr><th>width</th><th>Knudsen band</th><th>points</th><th>n: 2D</th><th>n: 1D</th>"
                "<th>T: 2D</th><th>T: 1D</th></tr>" + "".join(prow) + "</table>")
    figures = []
    with h5py.File(os.path.join(directory, "study.h5"), "r") as h5:
        groups = sorted(k for k in h5 if k.startswith("width_"))
        fig, axes = plt.subplots(1, len(groups), figsize=(4.2 * len(groups), 3.6), squeeze=False)
        for ax, g in zip(axes[0], groups):
            y = h5[g]["slab_y"][:]
            a, e, c = h5[g]["particle_rolls"][:], h5[g]["particle_rolls_error"][:], h5[g]["continuum_rolls"][:]
            for m in range(min(2, a.shape[1])):
                ax.errorbar(a[:, m], y, xerr=e[:, m], fmt="o", ms=3, color=f"C{m}", label=f"particles, m = {m + 1}")
                ax.plot(c[:, m], y, "-", color=f"C{m}", label=f"2D continuum, m = {m + 1}")
            ax.set_xlabel("roll amplitude (rms u_y / sqrt T)")
            ax.set_ylabel("y / sigma")
            ax.set_ylim(0, 0.6 * summary["height"])
            # the scale of the lower part of the bed, not of the few particles high above it
            low = y < 0.4 * summary["height"]
            top = np.nanmax(np.concatenate([a[low, :2].ravel(), c[low, :2].ravel()])) if low.any() else 1.0
            ax.set_xlim(0, 1.3 * top if np.isfinite(top) and top > 0 else 1.0)
            ax.set_title(f"width {h5[g].attrs['width']:g}", fontsize=9)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
        figures.append(img(fig, "The rolls per height and lateral mode: particles (excess power of the lateral "
                                "modes of the vertical momentum over their own noise, mean and standard error over "
                                "the replicas) and the 2D continuum's last output, measured alike."))
        fig, axes = plt.subplots(2, len(groups), figsize=(4.2 * len(groups), 6.4), squeeze=False)
        for i, g in enumerate(groups):
            y = h5[g]["y"][:]
            for row, (q, label) in enumerate((("density", "n sigma^d"), ("temperature", "T / epsilon"))):
                ax = axes[row][i]
                band(ax, y, h5[g]["particle_" + q][:], h5[g]["particle_" + q + "_error"][:], "particles")
                ax.plot(y, h5[g]["continuum_2d_" + q][:], "r-", lw=1, label="2D continuum, lateral mean")
                ax.plot(y, h5[g]["continuum_1d_" + q][:], "b--", lw=1, label="1D continuum")
                ax.set_xlim(0, 0.7 * summary["height"])
                ax.set_xlabel("y / sigma")
                ax.set_ylabel(label)
                ax.set_title(f"width {h5[g].attrs['width']:g}", fontsize=9)
                ax.grid(alpha=0.3)
                ax.legend(fontsize=7)
        figures.append(img(fig, "Laterally averaged profiles: particles (slab coarse-graining at the comparison "
                                "width), the 2D continuum's last output and the 1D steady solution."))
    pairing = []
    if "pairing" in summary:
        pr = summary["pairing"]
        rows = []
        for k in pr["per_kernel_width"].values():
            def t(f):
                return parting_cell(k, f, k['runs'])
            rows.append(f"<tr><td>{k['kernel_width']:g}</td><td>{t('density')}</td><td>{t('velocity')}</td>"
                        f"<td>{t('temperature')}</td>"
                        f"<td>{fmt(k['initial_rms_density'], 2)} / {fmt(k['initial_rms_velocity'], 2)} / "
                        f"{fmt(k['initial_rms_temperature'], 2)}</td>"
                        f"<td>{fmt(k['final_rms_density'], 2)} / {fmt(k['final_rms_velocity'], 2)} / "
                        f"{fmt(k['final_rms_temperature'], 2)}</td>"
                        f"<td>{fmt(k['final_roll_particles'], 3)} / {fmt(k['final_roll_continuum'], 3)}</td>"
                        f"<td>{k.get('failed_runs', 0)}</td></tr>")
        table = ("<table><tr><th>kernel width w</th><th>n parts after (runs that parted)</th><th>u parts after</th>"
                 "<th>T parts after</th><th>rms at the start n / u / T</th><th>rms at the end n / u / T</th>"
                 "<th>rolls at the end: particles / continuum</th><th>runs stopped</th></tr>" + "".join(rows) +
                 "</table>")
        with h5py.File(os.path.join(directory, "study.h5"), "r") as h5:
            groups = sorted(h5["pairing"]) if "pairing" in h5 else []
            fig, axes = plt.subplots(1, 3, figsize=(12.6, 3.6), squeeze=False)
            for ax, (f, label) in zip(axes[0], (("density", "n"), ("velocity", "u"), ("temperature", "T"))):
                for i, g in enumerate(groups):
                    d = h5["pairing"][g]
                    band(ax, d["time"][:], d[f"rms_{f}_hydrodynamic"][:], d[f"rms_{f}_hydrodynamic_error"][:],
                         f"w = {d.attrs['kernel_width']:g}", colour=f"C{i}")
                ax.axhline(summary.get("pairing_threshold", 0.1), color="0.5", ls=":", lw=1)
                ax.set_xlabel("time since the start / tau")
                ax.set_ylabel(f"rms difference of {label}")
                ax.grid(alpha=0.3)
                ax.legend(fontsize=7)
            ratios = plt.subplots(1, 2, figsize=(9.0, 3.6), squeeze=False)
            for i, g in enumerate(groups):
                d = h5["pairing"][g]
                if "y" not in d:
                    continue
                y = d["y"][:]
                axt, axn = ratios[1][0]
                axt.plot(d["temperature_ratio_first"][:], y, ":", color=f"C{i}",
                         label=f"w = {d.attrs['kernel_width']:g}, first output")
                axt.plot(d["temperature_ratio_final"][:], y, "-", color=f"C{i}", label=f"w = {d.attrs['kernel_width']:g}, end")
                axn.plot(d["density_ratio_final"][:], y, "-", color=f"C{i}", label=f"w = {d.attrs['kernel_width']:g}, end")
            for ax, label in zip(ratios[1][0], ("T", "n")):
                ax.axvline(1.0, color="0.5", lw=1)
                ax.set_ylim(0, 0.4 * summary["height"])
                ax.set_xlim(0, 2.5)
                ax.set_xlabel(f"{label}: continuum over particles (lateral means)")
                ax.set_ylabel("y / sigma")
                ax.grid(alpha=0.3)
                ax.legend(fontsize=7)
        fig.tight_layout()
        ratios[0].tight_layout()
        pairing = [
            "<h2>Paired with the particles</h2>",
            f"<p>The 2D continuum of width {pr['bed_width']:g} started from the particles' fields (kernel width w, "
            f"the mean over their snapshots within {pr['averaging_window'] / 2:g} of the start) at {pr['starts']} "
            f"times of each of {pr['replicas']} particle runs, and held against their fields at every output for "
            f"{pr['duration']:g} time units: rms differences in the hydrodynamic band (n over &lt;n&gt;, u over "
            "sqrt(&lt;T&gt;), T over &lt;T&gt;) and the time each first exceeds 0.1 (mean &plusmn; standard error "
            "over the runs that parted). The start's rms is the mesh's representation of the particles' fields; "
            "what grows from it is where the two descriptions part.</p>", table,
            img(fig, "The rms differences in the hydrodynamic band since the start, mean and standard error over the "
                     "runs, per kernel width; the dotted line is the parting threshold."),
            img(ratios[0], "Where the two part: the continuum's lateral means over the particles' per row, mean over "
                           "the runs, at the first output after the start and at the end (the lowest row is the "
                           "floor's)."),
        ]
    parts = [
        "<h1>granscale study: vibrated_bed_2d</h1>",
        f"<p>{summary['replicas']} particle replicas per width, r = {summary['restitution']:g}, "
        f"{summary['mass_per_width']:g} disks per unit width, height {summary['height']:g}; 2D continuum with the "
        f"{html.escape(summary['closure'])} closure from the 1D steady profile; rolls in slabs of "
        f"{summary['lateral_mode_slab']:g}, modes 1..{summary['lateral_modes']}.</p>",
        "<h2>Convection rolls</h2>",
        "<p>The particles' amplitude counts every correlated lateral flow (steady rolls and correlated "
        "fluctuations alike); the deterministic continuum's is its roll field. A roll of the particles where the "
        "continuum's decays is a flow the Navier-Stokes description does not hold.</p>", rolls,
        "<h2>Laterally averaged profiles</h2><p>Relative rms differences against the particles, by the Knudsen "
        "band of the particle data.</p>", profiles, *figures, *pairing,
        "<h2>Parameters</h2><pre>" + html.escape(params) + "</pre>",
    ]
    write_page(directory, "granscale study vibrated_bed_2d", parts)


def hcs_report(directory, summary):
    """The cooling gas's instability study (app/study_hcs.h)."""
    params = read_parameters(directory)
    rows = []
    for name, f in summary["restitutions"].items():
        rows.append(
            f"<tr><td>{f['restitution']:g}</td><td>{fmt(f['predicted_critical_size'])}</td>"
            f"<td>{fmt(f['measured_critical_size'])} &plusmn; {fmt(f['measured_critical_size_error'], 2)}</td>"
            f"<td>{html.escape(f['critical_size_verdict'])}</td>"
            f"<td>{fmt(f['predicted_cooling_term'])}</td><td>{fmt(f['cooling_term'])} &plusmn; "
            f"{fmt(f['cooling_term_error'], 2)}</td><td>{html.escape(f['cooling_term_verdict'])}</td>"
            f"<td>{fmt(f['predicted_viscous_term'])}</td><td>{fmt(f['viscous_term'])} &plusmn; "
            f"{fmt(f['viscous_term_error'], 2)}</td><td>{html.escape(f['viscous_term_verdict'])}</td></tr>")
    table = ("<table><tr><th>r</th><th>L_c theory</th><th>L_c particles</th><th>verdict</th>"
             "<th>zeta*/2 theory</th><th>cooling term</th><th>verdict</th><th>eta*/n theory</th>"
             "<th>viscous term</th><th>verdict</th></tr>" + "".join(rows) + "</table>")
    heat_rows = []
    for name, f in summary["restitutions"].items():
        heat_rows.append(
            f"<tr><td>{f['restitution']:g}</td><td>{fmt(f.get('heat_predicted_critical_size'))}</td>"
            f"<td>{fmt(f.get('heat_predicted_critical_size_of_the_fit'))}</td>"
            f"<td>{fmt(f.get('heat_measured_critical_size'))} &plusmn; "
            f"{fmt(f.get('heat_measured_critical_size_error'), 2)}</td><td>{f.get('heat_boxes_fitted', 0)}</td>"
            f"<td>{html.escape(f.get('heat_critical_size_verdict', 'not fitted'))}</td></tr>")
    heat_table = ("<table><tr><th>r</th><th>L_h theory</th><th>L_h, the fit of the theory's rates</th>"
                  "<th>L_h particles</th><th>boxes</th><th>verdict</th></tr>" + "".join(heat_rows) + "</table>")
    point_rows = []
    for name, p in summary["points"].items():
        point_rows.append(
            f"<tr><td>{p['restitution']:g}</td><td>{fmt(p['box_length'])}</td><td>{p['N']}</td>"
            f"<td>{fmt(p['box_over_critical_size'], 3)}</td><td>{fmt(p['measured_rate'])} &plusmn; "
            f"{fmt(p['measured_rate_error'], 2)}</td><td>{fmt(p['predicted_rate'])}</td>"
            f"<td>{fmt(p['z'], 2)}</td><td>{html.escape(p['verdict'])}</td>"
            f"<td>{fmt(p.get('heat_measured_rate'))} &plusmn; {fmt(p.get('heat_measured_rate_error'), 2)}</td>"
            f"<td>{fmt(p.get('heat_predicted_rate'))}</td><td>{fmt(p.get('heat_z'), 2)}</td>"
            f"<td>{html.escape(p.get('heat_verdict', '-'))}</td></tr>")
    points = ("<table><tr><th>r</th><th>L</th><th>N</th><th>L / L_c</th><th>shear rate, particles</th>"
              "<th>theory</th><th>z</th><th>verdict</th><th>heat rate, particles</th><th>theory</th><th>z</th>"
              "<th>verdict</th></tr>" + "".join(point_rows) + "</table>")
    def rate_figure(h5, prefix, marker, theory_lines, ylabel, caption):
        """The particles' rates of one mode against k^2 per restitution, with the theory's lines."""
        fig, ax = plt.subplots(figsize=(6.4, 4.2))
        for i, name in enumerate(sorted(k for k in h5 if k.startswith("restitution_"))):
            g = h5[name]
            if prefix + "measured_rate" not in g:
                continue
            c = COLOURS[i % len(COLOURS)]
            k2 = g["k_squared"][()]
            r = g.attrs["restitution"]
            ax.errorbar(k2, g[prefix + "measured_rate"][()], yerr=g[prefix + "measured_rate_error"][()], fmt=marker,
                        color=c, label=f"particles, r = {r:g}")
            theory_lines(ax, g, summary["restitutions"][f"r_{int(name[-3:]):03d}"], k2, c, r)
        ax.axhline(0, color="k", lw=0.5)
        ax.set_xlabel("k^2 sigma^2, k = 2 pi / L")
        ax.set_ylabel(ylabel)
        ax.legend(fontsize=7)
        return img(fig, caption)

    def shear_lines(ax, g, f, k2, c, r):
        grid = np.linspace(0, 1.1 * k2.max(), 50)
        ax.plot(grid, f["predicted_cooling_term"] - f["predicted_viscous_term"] * grid, "-", color=c,
                label=f"linear theory, r = {r:g}")
        if np.isfinite(f["cooling_term"]) and np.isfinite(f["viscous_term"]):
            ax.plot(grid, f["cooling_term"] - f["viscous_term"] * grid, ":", color=c)

    def heat_lines(ax, g, f, k2, c, r):
        ax.plot(k2, g["heat_predicted_rate"][()], "-", color=c, label=f"linear theory, r = {r:g}")

    with h5py.File(os.path.join(directory, "study.h5"), "r") as h5:
        figure = rate_figure(h5, "", "o", shear_lines, "shear mode rate per unit tau",
                             "The shear mode's growth rate in scaled units (tau = int sqrt(T) dt) against k^2: "
                             "particles (mean and standard error over the replicas), the linear stability of the "
                             "cooling state (solid) and the fit a - b k^2 to the particles (dotted); the critical "
                             "size is where a line crosses zero.")
        heat_figure = rate_figure(h5, "heat_", "s", heat_lines, "heat mode rate per unit tau",
                                  "The heat mode's rate (the longitudinal block's largest, where it is real) against "
                                  "k^2: particles, read through the theory's left eigenvector of the mode from their "
                                  "density, longitudinal momentum and energy modes (mean and standard error over the "
                                  "replicas), and the linear theory at the same boxes (solid).")
    pairing = []
    if "pairing" in summary:
        pr = summary["pairing"]
        rows = []
        for box in pr["per_box"].values():
            for k in box["per_kernel_width"].values():
                def t(f):
                    return parting_cell(k, f, k['replicas'])
                rows.append(f"<tr><td>{box['box_over_critical_size']:g} ({box['box_length']:.3g})</td>"
                            f"<td>{k['kernel_width']:g}</td><td>{t('density')}</td><td>{t('velocity')}</td>"
                            f"<td>{t('temperature')}</td>"
                            f"<td>{fmt(k['initial_rms_density'], 2)} / {fmt(k['initial_rms_velocity'], 2)} / "
                            f"{fmt(k['initial_rms_temperature'], 2)}</td>"
                            f"<td>{fmt(k['final_mean_temperature_ratio'], 4)} &plusmn; "
                            f"{fmt(k['final_mean_temperature_ratio_error'], 2)}</td><td>{k.get('failed_runs', 0)}</td></tr>")
        table_p = ("<table><tr><th>box / L_c (side)</th><th>kernel width w</th><th>n parts after (runs that parted)"
                   "</th><th>u parts after</th><th>T parts after</th><th>rms at the start n / u / T</th>"
                   "<th>&lt;T&gt; continuum / particles at the end</th><th>runs stopped</th></tr>" + "".join(rows) +
                   "</table>")
        with h5py.File(os.path.join(directory, "study.h5"), "r") as h5:
            fig, axes = plt.subplots(1, 3, figsize=(12.6, 3.6), squeeze=False)
            i = 0
            for bname in sorted(h5["pairing"]):
                for kname in sorted(h5["pairing"][bname]):
                    d = h5["pairing"][bname][kname]
                    label = f"box {d.attrs['box_over_critical_size']:g} L_c, w = {d.attrs['kernel_width']:g}"
                    for ax, f in zip(axes[0], ("density", "velocity", "temperature")):
                        band(ax, d["time"][:], d[f"rms_{f}"][:], d[f"rms_{f}_error"][:], label, colour=f"C{i}")
                    i += 1
            for ax, label in zip(axes[0], ("n", "u", "T")):
                ax.axhline(0.1, color="0.5", ls=":", lw=1)
                ax.set_xlabel("mean free times (at T = 1) since the start")
                ax.set_ylabel(f"rms difference of {label}")
                ax.grid(alpha=0.3)
                ax.legend(fontsize=7)
        fig.tight_layout()
        pairing = [
            "<h2>Paired with the particles</h2>",
            f"<p>At r = {pr['restitution']:g} the periodic-box continuum (Sonine) started from the particles' "
            f"fields (kernel width w, a Q2 cell per w) after {pr['start']:g} mean free times of cooling and held "
            f"against their fields for {pr['duration']:g} more, {pr['replicas']} particle runs per box: rms "
            "differences over the box (n over &lt;n&gt;, u over sqrt(&lt;T&gt;), T over &lt;T&gt;) and the time "
            "each first exceeds 0.1 (mean &plusmn; standard error over the runs that parted). Below the box's "
            "critical size the particles' flow is noise the continuum damps; above it both grow the shear mode.</p>",
            table_p,
            img(fig, "The rms differences since the start, mean and standard error over the runs; the dotted line is "
                     "the parting threshold."),
        ]
    parts = [
        "<h1>granscale study: hcs_instability</h1>",
        f"<p>{summary['replicas']} replicas per box, dimension {summary['dimension']}, packing fraction "
        f"{summary['packing_fraction']:g}, theory: {html.escape(summary['closure'])} closure; "
        f"{summary['agreeing']} of {summary['compared']} box rates agree within {summary['threshold']:g} standard "
        f"errors; {summary['particle_wall_seconds']:.3g} CPU s of particle runs.</p>",
        "<h2>Critical box size and the two terms of the shear rate</h2>",
        "<p>The fit of the particles' rates to a - b k^2 separates the cooling term (a, against zeta*/2) "
        "from the viscous term (b, against eta*/n): a failing verdict says which term of the linearised "
        "equations the particles contradict.</p>", table, figure,
        "<h2>The heat mode's critical box size</h2>",
        "<p>The heat mode (density, temperature and longitudinal flow together) is read from the particles by "
        "projecting their longitudinal modes on the theory's left eigenvector of it, which removes the two "
        "other longitudinal modes; its rates are fitted to a - b k^2 as the shear mode's, and the crossing is "
        "held against the same fit of the theory's own rates at the same boxes.</p>", heat_table, heat_figure,
        "<h2>Boxes</h2>", points, *pairing,
        "<h2>Parameters</h2><pre>" + html.escape(params) + "</pre>",
    ]
    write_page(directory, "granscale study hcs_instability", parts)


def point_value(point):
    """A sweep point's value as text: a number in its short form, or the word it was given."""
    v = point["value"]
    return f"{v:g}" if isinstance(v, (int, float)) else str(v)


def point_label(summary, name, point):
    """A sweep point in words: 'restitution = 0.9' (the entry's full name is in the caption)."""
    return f"{in_words(summary['sweep_entry'])} = {point_value(point)}" if "value" in point else name


def relative_difference(d):
    """(measured - reference) / |reference|, or None where there is no reference or it is 0."""
    if d.get("reference") is None or d.get("value") is None or d["reference"] == 0:
        return None
    if abs(d["reference"]) < 3 * (d.get("reference_error") or 0):
        return None  # a reference within three of its errors of zero: no scale to be relative to
    return (d["value"] - d["reference"]) / abs(d["reference"])


def sweep_table(summary):
    rows = []
    for name, point in summary["points"].items():
        label = point_label(summary, name, point)
        for q, d in point["quantities"].items():
            cls = {"agrees": "pass", "fails": "fail"}.get(d["verdict"], "none")
            rel = relative_difference(d)
            rows.append(f"<tr><td>{html.escape(label)}</td><td>{html.escape(in_words(q))}</td>"
                        f"<td>{fmt(d['value'], 5)} ± {fmt(d['error'], 2)}</td>"
                        f"<td>{fmt(d['reference'], 5)} ({html.escape(in_words(d['reference_key']))})</td>"
                        f"<td>{'n/a' if rel is None else f'{100 * rel:+.3g} %'}</td>"
                        f"<td>{fmt(d['z'], 3)}</td><td class={cls}>{d['verdict']}</td></tr>")
    return (f"<p>Points: {html.escape(summary['sweep_entry'])} = the value shown. Relative difference: "
            "(measured - reference) / |reference|.</p>"
            "<table><tr><th>point</th><th>quantity</th><th>measured ± standard error</th><th>reference</th>"
            "<th>relative difference</th><th>z</th><th>verdict</th></tr>" + "".join(rows) + "</table>")


def sweep_verdict_words(summary):
    """The sweep's verdict in words, one sentence per compared quantity: where it agrees with its
    reference, where it fails and by how much at the worst point."""
    points = list(summary["points"].items())
    if not points:
        return ""
    sentences = []
    for q in points[0][1]["quantities"]:
        agree, fail = [], []
        worst = None
        for name, point in points:
            d = point["quantities"][q]
            if d["verdict"] == "agrees":
                agree.append(point_value(point) if "value" in point else name)
            elif d["verdict"] == "fails":
                fail.append(point_label(summary, name, point))
                if d.get("z") is not None and (worst is None or abs(d["z"]) > abs(worst[1]["z"])):
                    worst = (point_label(summary, name, point), d)
        if not agree and not fail:
            continue
        reference = in_words(points[0][1]["quantities"][q]["reference_key"])
        text = f"<b>{html.escape(in_words(q))}</b> against {html.escape(reference)}: "
        if not fail:
            text += f"agrees at every compared point ({len(agree)})."
        else:
            text += (f"agrees at {len(agree)} of {len(agree) + len(fail)} compared points"
                     + (f" ({html.escape(in_words(summary['sweep_entry']))} = {html.escape(', '.join(agree))})"
                        if agree and len(agree) <= 4 else "")
                     + f"; fails at {len(fail)}")
            if worst is not None:
                rel = relative_difference(worst[1])
                text += (f", most at {html.escape(worst[0])} (z = {fmt(worst[1]['z'], 3)}"
                         + ("" if rel is None else f", {100 * rel:+.3g} %") + ")")
            text += "."
        sentences.append(f"<li>{text}</li>")
    return "<ul>" + "".join(sentences) + "</ul>" if sentences else ""


def in_words(name):
    """A parameter entry or a summary key as words for an axis or a title: 'Particles/Restitution' ->
    'restitution', 'Floor/Kind' -> 'floor kind', 'haff_slope' -> 'haff slope'."""
    parts = str(name).split("/")
    last = parts[-1]
    if len(parts) > 1 and parts[-2].lower() in ("floor", "lid", "thermal wall"):
        return f"{parts[-2].lower()} {last.lower()}"  # 'Floor/Kind' -> 'floor kind': whose kind
    return (last.lower() if len(parts) > 1 else last).replace("_", " ")


def sweep_figures(h5, summary):
    parts = []
    points = list(summary["points"].values())
    if summary["sweep_values"] and len(points) > 1:
        quantities = list(points[0]["quantities"])
        cols = min(3, len(quantities))
        rows = (len(quantities) + cols - 1) // cols
        fig, axes = plt.subplots(rows, cols, figsize=(4.3 * cols, 3.4 * rows), squeeze=False)
        words = not all(isinstance(v, (int, float)) for v in summary["sweep_values"])
        # words (a Selection entry's values) are categories: one tick each, in the sweep's order
        x = np.arange(len(points)) if words else np.array(summary["sweep_values"])
        for ax, q in zip(axes.flat, quantities):
            v = np.array([p["quantities"][q]["value"] for p in points], dtype=float)
            e = np.array([p["quantities"][q]["error"] for p in points], dtype=float)
            r = np.array([np.nan if p["quantities"][q]["reference"] is None else p["quantities"][q]["reference"]
                          for p in points], dtype=float)
            ax.errorbar(x, v, e, fmt="ko", ms=4, label="particles")
            ax.plot(x, r, "r^--", ms=5, lw=0.8, label=in_words(points[0]["quantities"][q]["reference_key"]))
            ax.set_xlabel(in_words(summary["sweep_entry"]))
            if words:
                ax.set_xticks(x)
                ax.set_xticklabels(summary["sweep_values"], fontsize=8)
            ax.set_title(in_words(q), fontsize=9)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
        for ax in list(axes.flat)[len(quantities):]:
            ax.axis("off")
        fig.tight_layout()  # each row's x label clear of the titles below it
        parts.append(img(fig, f"Each quantity against the swept entry {summary['sweep_entry']} (error bars: one "
                              "standard error over the replicas) and its reference."))
    grp = h5.get("points")
    if grp is not None and any("resolution" in grp[k] for k in grp):
        fig, axes = plt.subplots(1, 3, figsize=(13, 3.6))
        for i, k in enumerate(grp):
            if "resolution" not in grp[k]:
                continue
            r = grp[k]["resolution"]
            w = r["widths"][:]
            label = point_label(summary, k, points[i])
            for ax, field in zip(axes, ["pressure_mass", "temperature_mass", "density_mass"]):
                ax.errorbar(w, r[field][:], r[field + "_error"][:], fmt="o-", ms=3,
                            color=COLOURS[i % len(COLOURS)], label=label)
        for ax, name in zip(axes, ["pressure", "temperature", "density"]):
            ax.set_xscale("log")
            ax.set_xlabel("coarse-graining width w / sigma")
            ax.set_ylabel(f"mass-averaged local {name}")
            ax.grid(alpha=0.3, which="both")
        axes[0].legend(fontsize=7)
        parts.append(img(fig, "The seed's scale-dependence argument: pressure, temperature and density "
                              "coarse-grained on a grid at width w, mass averaged (output.h5 /resolution of each "
                              "replica, combined). A resolution-independent plateau means scale separation."))
    if grp is not None and any("work_precision" in grp[k] for k in grp):
        fig, ax = plt.subplots(figsize=(6.5, 4.2))
        for i, k in enumerate(grp):
            if "work_precision" not in grp[k]:
                continue
            wp = grp[k]["work_precision"]
            c = COLOURS[i % len(COLOURS)]
            label = point_label(summary, k, points[i])
            ax.loglog(wp["particle_seconds"][:], wp["particle_error"][:], "o-", color=c, ms=4,
                      label=label + ": particles (1, 2, ... replicas)")
            ax.loglog(wp["continuum_seconds"][:], np.maximum(wp["continuum_error"][:], 1e-16), "s--", color=c,
                      ms=4, label="0D continuum (tolerance 1e-2 .. 1e-8)")
            ax.axhline(max(wp.attrs["model_error"], 1e-16), color=c, lw=0.8, ls=":")
        ax.set_xlabel("CPU seconds")
        ax.set_ylabel("relative error of T")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=6)
        parts.append(img(fig, "Run time against error for the temperature: the particles' statistical error, "
                              "the 0D continuum's time-integration error, and (dotted) the model error "
                              "|T_particles / T_continuum - 1|."))
    if grp is not None and any("continuum" in grp[k] for k in grp):
        fig, ax = plt.subplots(figsize=(6, 4))
        for i, k in enumerate(grp):
            if "continuum" not in grp[k]:
                continue
            c = COLOURS[i % len(COLOURS)]
            label = point_label(summary, k, points[i])
            ax.plot(grp[k]["timeseries"]["time"][:], grp[k]["timeseries"]["temperature"][:], color=c, lw=1.0,
                    label=label + " particles")
            ax.plot(grp[k]["continuum"]["time"][:], grp[k]["continuum"]["temperature"][:], color=c, ls="--",
                    lw=1.0, label="0D continuum")
        ax.set_xlabel("t / tau")
        ax.set_ylabel("T / epsilon")
        ax.set_yscale("log")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7)
        parts.append(img(fig, "Temperature against time: the first replica of each point and the 0D continuum "
                              f"({summary['continuum_model']})."))
    return "".join(parts)


def sweep_report(directory, summary):
    params = read_parameters(directory)
    with h5py.File(os.path.join(directory, "study.h5"), "r") as h5:
        parts = [
            f"<h1>granscale sweep study: {html.escape(os.path.basename(summary['scene_file']))}</h1>",
            f"<p>{summary['replicas']} replicas per point, {summary['agreeing']} of {summary['compared']} "
            f"comparisons agree within {summary['threshold']:g} standard errors; "
            f"{summary['particle_wall_seconds']:.3g} CPU s of particle runs.</p>",
            sweep_verdict_words(summary),
            "<h2>Verdicts</h2>", sweep_table(summary), "<h2>Figures</h2>", sweep_figures(h5, summary),
            "<h2>Parameters</h2><pre>" + html.escape(params) + "</pre>",
        ]
    write_page(directory, "granscale sweep study", parts)


REGIME_AXES = [("sqrt_one_minus_r2", "sqrt(1 - r^2)"), ("bulk_knudsen", "bulk Kn (median, compared points)"),
               ("n_one_minus_r", "N (1 - r)")]
QUANTITY_LABELS = {"density": "n", "temperature": "T", "pressure": "p", "pressure_yy": "p_yy", "velocity": "u",
                   "shear_stress": "shear stress"}


def minimum_cell(m):
    """One temperature minimum (app/study.cc minimum_json) as a table cell."""
    if not m or m.get("y") is None:
        return "<td>-</td>"
    if not m["interior"]:
        return f"<td>none: lowest at y = {fmt(m['y'], 3)} (an end)</td>"
    err = f" &plusmn; {fmt(m['temperature_error'], 2)}" if m.get("temperature_error") is not None else ""
    z = f", {fmt(m['rise_z'], 2)} SE" if m.get("rise_z") is not None else ""
    return (f"<td>y = {fmt(m['y'], 3)}, T = {fmt(m['temperature'], 3)}{err}, Kn {fmt(m['knudsen'], 2)}; "
            f"rise &times;{fmt(m['rise'], 3)}{z}</td>")


def temperature_minimum_table(rows, closures):
    """rows: (label, particle minimum, {closure: minimum})."""
    head = ("<table><tr><th></th><th>particles</th>" + "".join(f"<th>{html.escape(c)}</th>" for c in closures)
            + "</tr>")
    body = "".join(f"<tr><td>{label}</td>" + minimum_cell(pm) + "".join(minimum_cell(cm.get(c)) for c in closures)
                   + "</tr>" for label, pm, cm in rows)
    return head + body + "</table>"


def regime_report(directory, summary):
    points = list(summary["points"].values())
    closures = list(points[0]["closures"])
    quantities = [q for q in ["density", "temperature", "pressure_yy", "velocity"]
                  if any(q in p["closures"][c] for p in points for c in closures)]
    fig, axes = plt.subplots(len(REGIME_AXES), len(quantities), figsize=(4.2 * len(quantities), 3.4 * len(REGIME_AXES)),
                             squeeze=False)
    for row, (key, label) in enumerate(REGIME_AXES):
        for col, q in enumerate(quantities):
            ax = axes[row][col]
            for k, c in enumerate(closures):
                x, y, e = [], [], []
                for p in points:
                    d = p["closures"][c].get(q)
                    if d and d["compared_points"] > 0 and d["rms_relative_difference"] is not None:
                        x.append(p[key])
                        y.append(100 * d["rms_relative_difference"])
                        e.append(100 * (d["rms_relative_error"] or 0))
                if x:
                    order = np.argsort(x)
                    ax.errorbar(np.array(x)[order], np.array(y)[order], yerr=np.array(e)[order], marker="o", ms=3,
                                lw=1, capsize=2, color=COLOURS[k % len(COLOURS)], label=c)
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.set_xlabel(label)
            ax.set_ylabel(f"rms difference of {QUANTITY_LABELS.get(q, q)}, Kn < 0.1 (%)")
            ax.grid(alpha=0.3, which="both")
    axes[0][0].legend(fontsize=7)
    rows = []
    for name, p in summary["points"].items():
        cells = []
        for c in closures:
            vals = [f"{QUANTITY_LABELS.get(q, q)} {100 * p['closures'][c][q]['rms_relative_difference']:.1f} %"
                    for q in quantities if q in p["closures"][c]
                    and p["closures"][c][q]["rms_relative_difference"] is not None]
            cells.append("<td>" + (", ".join(vals) or "not converged") + "</td>")
        f = p.get("local_tests", {}).get(closures[0].replace("_measured", ""), {}).get("fourier", {})
        rows.append(f"<tr><td><a href='{name}/report.html'>{name}</a></td><td>{p['restitution']:g}</td>"
                    f"<td>{fmt(p['sqrt_one_minus_r2'], 3)}</td><td>{fmt(p['bulk_knudsen'], 3)}</td>"
                    f"<td>{fmt(p['n_one_minus_r'], 3)}</td><td>{fmt(f.get('factor'), 3)}</td>" + "".join(cells) + "</tr>")
    table = ("<table><tr><th>point</th><th>r</th><th>sqrt(1 - r^2)</th><th>bulk Kn</th><th>N (1 - r)</th>"
             f"<th>heat flux / Fourier ({html.escape(closures[0])})</th>"
             + "".join(f"<th>{html.escape(c)}, Kn &lt; 0.1</th>" for c in closures) + "</tr>" + "".join(rows) + "</table>")
    parts = [f"<h1>granscale regime map: {html.escape(os.path.basename(summary['study_file']))}</h1>",
             f"<p>{len(points)} points of {html.escape(summary['sweep_entries'])}; each point is a whole paired study "
             "(linked). The error of a closure in the hydrodynamic band (local Kn &lt; 0.1) against the "
             "scale-separation parameters; error bars: the rms relative error of the particle data (the "
             "resolution of the rms).</p>",
             img(fig, "Regime map: rms relative difference continuum - particles over the points with local Kn "
                      "< 0.1, per closure and quantity, against sqrt(1 - r^2) (the seed's scale-separation "
                      "argument), the bulk Knudsen number and N (1 - r)."),
             table,
             "<h2>Temperature minimum</h2><p>The lowest temperature over the compared points, where it is, the "
             "local Knudsen number there, and the largest temperature above it divided by it (with the excess "
             "in standard errors of the particle data); 'none' when the lowest point is an end of the compared "
             "range. The mu grad n heat flux is what lets a continuum profile rise above a minimum.</p>",
             temperature_minimum_table(
                 [(f"<a href='{name}/report.html'>{name}</a>, r = {p['restitution']:g}",
                   p.get("particle_temperature_minimum"),
                   {c: p["closures"][c].get("temperature_minimum") for c in closures}) for name, p in summary["points"].items()],
                 closures),
             "<h2>Parameters</h2><pre>" + html.escape(read_parameters(directory)) + "</pre>"]
    write_page(directory, "granscale regime map", parts)


def headline(directory):
    """One line for the index page."""
    try:
        with open(os.path.join(directory, "summary.json")) as f:
            summary = json.load(f)
    except (OSError, ValueError):
        return None
    if summary.get("study") == "sweep":
        return (os.path.basename(summary["scene_file"]) + " sweep",
                f"{summary['agreeing']} of {summary['compared']} comparisons agree")
    if summary.get("study") == "hcs_instability":
        sizes = [f"r = {f['restitution']:g}: L_c {fmt(f['measured_critical_size'], 3)} +- "
                 f"{fmt(f['measured_critical_size_error'], 2)} (theory {fmt(f['predicted_critical_size'], 3)})"
                 for f in summary["restitutions"].values()]
        return "hcs_instability", "; ".join(sizes)
    if summary.get("study") == "regime_map":
        return (os.path.basename(summary["study_file"]) + " regime map",
                f"{len(summary['points'])} points of {summary['sweep_entries']}")
    if "study" in summary:
        verdicts = []
        for name, m in summary.get("continuum", {}).items():
            if not m.get("converged"):
                verdicts.append(f"{name}: not converged")
                continue
            fails = [q for q, d in m["quantities"].items() if d["verdict"] != "agrees"]
            verdicts.append(f"{name}: " + ("agrees" if not fails else "fails in " + ", ".join(fails)))
        best = closest_in_hydrodynamic_band(summary)
        if best is not None:
            verdicts.insert(0, f"closest in Kn < 0.1: {best[0]} ({100 * best[1]:.1f} % mean rms)")
        return summary["study"], "; ".join(verdicts)
    if "scene" in summary:
        return summary["scene"], f"T = {fmt(summary.get('granular_temperature'))}, p = {fmt(summary.get('pressure'))}"
    return None


def write_index(parent):
    rows = []
    for entry in sorted(os.listdir(parent)):
        d = os.path.join(parent, entry)
        if os.path.isdir(d) and os.path.exists(os.path.join(d, "report.html")):
            h = headline(d)
            if h:
                rows.append(f"<tr><td><a href='{html.escape(entry)}/report.html'>{html.escape(entry)}</a></td>"
                            f"<td>{html.escape(h[0])}</td><td>{html.escape(h[1])}</td></tr>")
    with open(os.path.join(parent, "index.html"), "w") as f:
        f.write(f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>granscale reports</title>{STYLE}"
                "</head><body><h1>granscale reports</h1><table><tr><th>report</th><th>study or scene</th>"
                "<th>headline</th></tr>" + "".join(rows) + "</table></body></html>")


def is_regime_map(directory):
    try:
        with open(os.path.join(directory, "summary.json")) as f:
            return json.load(f).get("study") == "regime_map"
    except (OSError, ValueError):
        return False


def main(directory):
    directory = os.path.abspath(directory)
    if os.path.exists(os.path.join(directory, "study.h5")) or is_regime_map(directory):
        study_report(directory)
    elif os.path.exists(os.path.join(directory, "output.h5")):
        sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
        import report_homogeneous
        report_homogeneous.main(directory)
    else:
        sys.exit(f"report: {directory} holds neither study.h5 nor output.h5")
    write_index(os.path.dirname(directory))
    print(f"report: {os.path.join(directory, 'report.html')}")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
