"""The reports of the 2D studies: the vibrated bed in 2D (vibrated_bed_2d) and the cooling gas's
critical box sizes (hcs_instability), each with its pairing of the particles' fields."""
import html
import os

import h5py
from report_page import COLOURS, band, fmt, img, percent, read_parameters, write_page  # first: it sets matplotlib's off-screen backend
import matplotlib.pyplot as plt
import numpy as np


def parting_cell(k, field, runs):
    """A pairing's parting time of one field: mean, standard error, and how many of the runs parted."""
    return (f"{fmt(k['parting_time_' + field], 3)} &plusmn; {fmt(k['parting_time_' + field + '_error'], 2)}"
            f" ({k['parting_time_' + field + '_runs']} of {runs})")


def parting_words(per_width, label):
    """'n after 4.67 ± 0.67' for the field that parts first (the lowest mean parting time), or 'none parts'."""
    first = None
    for f, short in (("density", "n"), ("velocity", "u"), ("temperature", "T")):
        t = per_width.get(f"parting_time_{f}")
        if t is not None and (first is None or t < first[1]):
            first = (short, t, per_width.get(f"parting_time_{f}_error"))
    if first is None:
        return f"{label}: none of n, u, T parts within the duration"
    return f"{label}: {first[0]} parts first, after {fmt(first[1], 3)} &plusmn; {fmt(first[2], 2)}"


def hcs_verdict_words(summary):
    """The instability study's verdict in words: per restitution the critical box size and the two
    terms against the theory, and where the paired continuum parts from the particles first."""
    items = []
    for f in summary["restitutions"].values():
        measured, predicted = f["measured_critical_size"], f["predicted_critical_size"]
        rel = (f" ({100 * (measured - predicted) / predicted:+.3g} %)"
               if measured is not None and predicted else "")
        items.append(f"<li>r = {f['restitution']:g}: the shear mode's critical box size from the particles, "
                     f"{fmt(measured)} &plusmn; {fmt(f['measured_critical_size_error'], 2)}, against the linear "
                     f"theory's {fmt(predicted)}{rel}: <b>{html.escape(f['critical_size_verdict'])}</b>; the cooling "
                     f"term {html.escape(f['cooling_term_verdict'])}, the viscous term "
                     f"{html.escape(f['viscous_term_verdict'])}; the heat mode's critical size "
                     f"{html.escape(f['heat_critical_size_verdict'])}.</li>")
    if "pairing" in summary:
        for box in summary["pairing"]["per_box"].values():
            parts = [parting_words(k, f"w = {k['kernel_width']:g}") for k in box["per_kernel_width"].values()]
            items.append(f"<li>Paired at a box of {box['box_over_critical_size']:g} L_c (mean free times since the "
                         f"start): {'; '.join(parts)}.</li>")
    return "<p><b>Verdict:</b></p><ul>" + "".join(items) + "</ul>"


def bed_2d_verdict_words(summary):
    """The 2D bed's verdict in words: per width the rolls of both and the hydrodynamic band's profile
    errors of the 2D continuum against the 1D one, and where the paired continuum parts first."""
    items = []
    for w in summary["per_width"].values():
        d = w["profiles_hydrodynamic"]
        items.append(f"<li>width {w['width']:g}: rolls {fmt(w['particle_roll_amplitude'], 3)} &plusmn; "
                     f"{fmt(w['particle_roll_amplitude_error'], 2)} in the particles, "
                     f"{fmt(w['continuum_roll_amplitude'], 3)} in the 2D continuum; in the hydrodynamic band "
                     f"(Kn &lt; 0.1, {d['points']} points) n / T rms {percent(d['rms_n_2d'])} / "
                     f"{percent(d['rms_T_2d'])} % (2D) against {percent(d['rms_n_1d'])} / {percent(d['rms_T_1d'])} % "
                     "(1D).</li>")
    if "pairing" in summary:
        parts = [parting_words(k, f"w = {k['kernel_width']:g}") for k in summary["pairing"]["per_kernel_width"].values()]
        items.append(f"<li>Paired at width {summary['pairing']['bed_width']:g} (time since the start, hydrodynamic "
                     f"band): {'; '.join(parts)}.</li>")
    return "<p><b>Verdict:</b></p><ul>" + "".join(items) + "</ul>"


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
        fig, axes = plt.subplots(1, len(groups), figsize=(4.2 * len(groups) + 1.6, 3.6), squeeze=False,
                                 layout="constrained")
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
        axes[0][-1].legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0))  # beside the data, not on it
        figures.append(img(fig, "The rolls per height and lateral mode: particles (excess power of the lateral "
                                "modes of the vertical momentum over their own noise, mean and standard error over "
                                "the replicas) and the 2D continuum's last output, measured alike."))
        fig, axes = plt.subplots(2, len(groups), figsize=(4.2 * len(groups), 6.4), squeeze=False,
                                 layout="constrained")  # the upper row's x labels clear of the lower titles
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
        "<h1>granscale study: vibrated_bed_2d</h1>", bed_2d_verdict_words(summary),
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
        "<h1>granscale study: hcs_instability</h1>", hcs_verdict_words(summary),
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
