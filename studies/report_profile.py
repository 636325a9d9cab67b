"""The report of a profile study (vibrated_bed, inclined_channel): the verdict by Knudsen band,
the profiles, z, the local constitutive tests, the walls, the temperature minimum."""
import html
import os

import h5py
from report_page import COLOURS, band, fmt, img, read_parameters, text, write_page  # first: it sets matplotlib's off-screen backend
import matplotlib.pyplot as plt
import numpy as np


def models(h5):
    return [name for name in h5["continuum"]] if "continuum" in h5 else []


def compared_top(h5):
    """Largest height of the compared points (all points if none is compared)."""
    p = h5["particles"]
    y, used = p["y"][:], p["compared"][:] > 0
    return y[used].max() if used.any() else y.max()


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


def not_converged_row(name, m, columns):
    """A table row for a continuum run that did not converge: its name and its message."""
    return (f"<tr><td>{html.escape(name)}</td><td colspan={columns} class=fail>did not converge: "
            f"{html.escape(m.get('message', ''))}</td></tr>")


def verdict_table(summary):
    rows = []
    for name, m in summary["continuum"].items():
        if not m.get("converged"):
            rows.append(not_converged_row(name, m, 8))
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


def glance_table(summary):
    """One row per closure, one column per quantity: the rms relative difference in the hydrodynamic
    band with its error, shaded by that band's verdict (the whole table follows it, folded)."""
    quantities = []
    for m in summary["continuum"].values():
        for q in m.get("quantities", {}):
            if q not in quantities:
                quantities.append(q)
    rows = []
    for name, m in summary["continuum"].items():
        if not m.get("converged"):
            rows.append(not_converged_row(name, m, len(quantities)))
            continue
        cells = []
        for q in quantities:
            d = m["quantities"].get(q, {}).get("bands", {}).get("hydrodynamic")
            if d is None or d["compared_points"] == 0:
                cells.append("<td>-</td>")
                continue
            cls = "pass" if d["verdict"] == "agrees" else "fail"
            cells.append(f"<td class={cls}>{100 * d['rms_relative_difference']:.1f} ± "
                         f"{100 * d['rms_relative_error']:.1f} %</td>")
        rows.append(f"<tr><td>{html.escape(name)}</td>" + "".join(cells) + "</tr>")
    return ("<p>At a glance: the rms relative difference continuum - particles over the points with local Kn "
            "&lt; 0.1, with its error; green where the closure agrees there within the errors.</p>"
            "<table><tr><th>closure</th>" + "".join(f"<th>{html.escape(q)}</th>" for q in quantities) + "</tr>"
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


def profile_report(directory, summary):
    """The report of a profile study (vibrated_bed, inclined_channel)."""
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
            "<h2>Verdicts</h2>", glance_table(summary),
            "<details><summary>Every band and every failing region</summary>"
            "<p>The verdict of a quantity is that of the points whose local Knudsen number (particle data, "
            "docs/models.md) is below 0.1; the other bands are shown beside it.</p>" + verdict_table(summary)
            + "</details>",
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
