#!/usr/bin/env python3
"""Short self-contained HTML report of a homogeneous particle run.

Usage: report_homogeneous.py RUN_DIR
Reads RUN_DIR/summary.json and RUN_DIR/output.h5 (docs/outputs.md) and writes
RUN_DIR/report.html with the headline figures, their kinetic-theory
references and time-series plots (PNG embedded, so the file stands alone).
"""
import html
import json
import sys

import h5py
from report_page import figure_png, write_page  # first: it sets matplotlib's off-screen backend
import matplotlib.pyplot as plt
import numpy as np


def value(summary, key, digits=5):
    v = summary.get(key)
    if v is None:
        return "n/a"
    e = summary.get(key + "_error")
    if isinstance(v, float):
        text = f"{v:.{digits}g}"
        if isinstance(e, float):
            text += f" ± {e:.2g}"
        return text
    return html.escape(str(v))


def main(run_dir):
    with open(f"{run_dir}/summary.json") as f:
        s = json.load(f)
    with h5py.File(f"{run_dir}/output.h5", "r") as f:
        ts = {k: f["timeseries"][k][()] for k in f["timeseries"].keys()}

    rows = []

    def row(label, key, reference_key=None, note=""):
        ref = value(s, reference_key) if reference_key else ""
        verdict = ""
        if reference_key and isinstance(s.get(key), float) and isinstance(s.get(reference_key), float):
            err = s.get(key + "_error")
            diff = s[key] - s[reference_key]
            rel = diff / s[reference_key] if s[reference_key] else float("nan")
            if isinstance(err, float) and err > 0:
                verdict = f"{100 * rel:+.2f} % ({abs(diff) / err:.1f} σ)"
            else:
                verdict = f"{100 * rel:+.2f} %"
        rows.append(
            f"<tr><td>{label}</td><td>{value(s, key)}</td><td>{ref}</td><td>{verdict}</td><td>{note}</td></tr>")

    driven = s["scene"] == "homogeneous_driven"
    if driven:
        row("T<sub>g</sub>/T<sub>b</sub>", "temperature_ratio", "temperature_ratio_theory",
            "energy balance, Maxwellian cooling rate, discrete kicks")
        row("T<sub>g</sub>/T<sub>b</sub> (Sonine)", "temperature_ratio", "temperature_ratio_theory_sonine",
            "energy balance with the measured a<sub>2</sub>")
    row("granular temperature", "granular_temperature")
    row("pressure p", "pressure")
    row("p / (n T)", "compressibility_factor", "compressibility_factor_enskog", "Enskog")
    row("collision frequency", "collision_frequency", "collision_frequency_enskog", "Enskog at the measured T")
    row("Sonine a<sub>2</sub>", "sonine_a2", "sonine_a2_theory_white_noise" if driven else "sonine_a2_theory_cooling",
        "van Noije-Ernst, first Sonine")
    if not driven:
        row("d ln T / d(collisions per particle)", "haff_slope", "haff_slope_theory", "Haff's law")
    row("energy injection rate per particle", "energy_injection_rate")
    row("energy dissipation rate per particle", "energy_dissipation_rate")

    t = ts["time"]
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.4))
    axes[0].plot(t, ts["temperature_mean"], lw=0.8)
    if driven:
        axes[0].axhline(s["bath_temperature"] * s["temperature_ratio_theory"], color="k", ls="--",
                        label="energy balance")
        axes[0].legend()
    axes[0].set_xlabel("t / tau")
    axes[0].set_ylabel("T / epsilon (window mean)")
    axes[1].plot(t, ts["pressure"], lw=0.8, label="total")
    axes[1].plot(t, ts["pressure_kinetic"], lw=0.8, label="kinetic")
    axes[1].plot(t, ts["pressure_collisional"], lw=0.8, label="collisional")
    axes[1].set_xlabel("t / tau")
    axes[1].set_ylabel("p sigma^d / epsilon (window mean)")
    axes[1].legend()
    axes[2].plot(t, ts["sonine_a2"], lw=0.6)
    axes[2].axhline(0, color="k", lw=0.5)
    axes[2].set_xlabel("t / tau")
    axes[2].set_ylabel("a$_2$ (instantaneous)")
    for ax in axes:
        ax.axvspan(t[0] - ts["window"][0], s["transient"], color="0.9", zorder=-1)
    fig.subplots_adjust(wspace=0.35)
    png = figure_png(fig, dpi=110)

    figures = [
        ("scene", "scene"), ("dimension", "dimension"), ("N", "N"), ("packing fraction", "packing_fraction"),
        ("restitution", "restitution"), ("collisions", "collisions"), ("events", "events"),
        ("simulated time", "simulated_time"), ("wall seconds", "wall_seconds"),
        ("collisions per second", "collisions_per_second")]
    run_rows = "".join(f"<tr><td>{a}</td><td>{value(s, b)}</td></tr>" for a, b in figures)
    parts = [
        f"<h1>granscale run: {html.escape(s['scene'])}, {s['dimension']}D</h1>",
        f"<p>Run directory <code>{html.escape(run_dir)}</code>. Averages over the production samples (after the "
        f"transient t &lt; {s['transient']}, shaded in the plots); errors are standard errors from block averaging. "
        "Definitions: <code>docs/outputs.md</code>.</p>",
        f"<h2>Run</h2><table>{run_rows}</table>",
        "<h2>Headline figures against kinetic theory</h2><table><tr><th>quantity</th><th>measured</th>"
        f"<th>reference</th><th>difference</th><th>reference is</th></tr>{''.join(rows)}</table>",
        f'<h2>Time series</h2><figure><img src="data:image/png;base64,{png}"><figcaption>Temperature, pressure and '
        "a<sub>2</sub> against time (the transient shaded); output.h5 /timeseries.</figcaption></figure>",
    ]
    write_page(run_dir, f"granscale: {s['scene']}", parts)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
