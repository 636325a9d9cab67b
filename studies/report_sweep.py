"""The reports of a sweep study and of a regime map: the verdict in words, the tables and the
figures against the swept entry or the scale-separation parameters."""
import html
import os

import h5py
from report_page import COLOURS, fmt, img, in_words, read_parameters, text, write_page  # first: it sets matplotlib's off-screen backend
from report_profile import temperature_minimum_table
import matplotlib.pyplot as plt
import numpy as np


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
        # values over two decades or more (a damping time from 0.05 to 1000) on a log axis
        decades = not words and np.all(x > 0) and x.max() >= 100 * x.min()
        for ax, q in zip(axes.flat, quantities):
            v = np.array([p["quantities"][q]["value"] for p in points], dtype=float)
            e = np.array([p["quantities"][q]["error"] for p in points], dtype=float)
            r = np.array([np.nan if p["quantities"][q]["reference"] is None else p["quantities"][q]["reference"]
                          for p in points], dtype=float)
            ax.errorbar(x, v, e, fmt="ko", ms=4, label="particles")
            ax.plot(x, r, "r^--", ms=5, lw=0.8, label=in_words(points[0]["quantities"][q]["reference_key"]))
            ax.set_xlabel(in_words(summary["sweep_entry"]))
            if decades:
                ax.set_xscale("log")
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
        fig, axes = plt.subplots(1, 3, figsize=(13, 3.6), layout="constrained")  # labels clear of the neighbours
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


def regime_verdict_words(summary, closures, quantities):
    """The map's verdict in words: which closure comes closest in the hydrodynamic band at how many
    points (the lowest mean rms over the quantities), and for it how each quantity's error runs from
    the most to the least separated point (sqrt(1 - r^2) lowest first)."""
    named = list(summary["points"].items())

    def rms(p, c, q):
        d = p["closures"][c].get(q)
        return d["rms_relative_difference"] if d and d["compared_points"] > 0 else None

    wins = {c: 0 for c in closures}
    for _, p in named:
        means = {}
        for c in closures:
            values = [rms(p, c, q) for q in quantities if rms(p, c, q) is not None]
            if values:
                means[c] = np.mean(values)
        if means:
            wins[min(means, key=means.get)] += 1
    compared = sum(wins.values())
    if compared == 0:
        return "<p><b>Verdict:</b> no closure could be compared in the hydrodynamic band (local Kn &lt; 0.1) at any point.</p>"
    best = max(closures, key=lambda c: wins[c])
    text = (f"<b>Verdict:</b> in the hydrodynamic band (local Kn &lt; 0.1) {html.escape(best)} comes closest at "
            f"{wins[best]} of {compared} compared points")
    others = [f"{html.escape(c)} at {wins[c]}" for c in closures if c != best and wins[c] > 0]
    text += (" (" + ", ".join(others) + ")" if others else "") + "."
    ordered = sorted(named, key=lambda item: item[1]["sqrt_one_minus_r2"])
    runs = []
    for q in quantities:
        values = [(p["sqrt_one_minus_r2"], rms(p, best, q)) for _, p in ordered if rms(p, best, q) is not None]
        if len(values) >= 2:
            runs.append(f"{QUANTITY_LABELS.get(q, q)} from {100 * values[0][1]:.1f} % at sqrt(1 - r^2) = "
                        f"{values[0][0]:.2g} to {100 * values[-1][1]:.1f} % at {values[-1][0]:.2g}")
        elif values:
            runs.append(f"{QUANTITY_LABELS.get(q, q)} {100 * values[0][1]:.1f} % at sqrt(1 - r^2) = {values[0][0]:.2g}")
    if runs:
        text += f" Its rms relative difference: {'; '.join(runs)}."
    return f"<p>{text}</p>"


def regime_report(directory, summary):
    points = list(summary["points"].values())
    closures = list(points[0]["closures"])
    quantities = [q for q in ["density", "temperature", "pressure_yy", "velocity"]
                  if any(q in p["closures"][c] for p in points for c in closures)]
    fig, axes = plt.subplots(len(REGIME_AXES), len(quantities), figsize=(3.9 * len(quantities), 3.3 * len(REGIME_AXES)),
                             squeeze=False, layout="constrained")  # each y label clear of its left neighbour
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
            ax.set_ylabel(f"rms difference of {QUANTITY_LABELS.get(q, q)} (%), Kn < 0.1")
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
             regime_verdict_words(summary, closures, quantities),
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
