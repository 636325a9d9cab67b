#!/usr/bin/env python3
"""Self-contained HTML report of a paired particle/continuum study.

Usage: report.py DIR

DIR is a study directory (study.h5 and summary.json written by
`granscale study`, docs/outputs.md) or a homogeneous particle run (then the
short report of report_homogeneous.py is written).  Writes DIR/report.html
with the figures embedded as PNG, the parameters, the tables and a verdict per
quantity, and DIR/../index.html over every report next to it.
"""
import html
import json
import os
import sys

from report_page import STYLE, fmt
from report_profile import closest_in_hydrodynamic_band, profile_report
from report_pairing import bed_2d_report, hcs_report
from report_sweep import regime_report, sweep_report


def study_report(directory):
    """DIR/report.html of a study directory, by the study's kind."""
    with open(os.path.join(directory, "summary.json")) as f:
        summary = json.load(f)
    kind = summary["study"]
    if kind == "sweep":
        sweep_report(directory, summary)
    elif kind == "regime_map":
        regime_report(directory, summary)
    elif kind == "hcs_instability":
        hcs_report(directory, summary)
    elif kind == "vibrated_bed_2d":
        bed_2d_report(directory, summary)
    else:
        profile_report(directory, summary)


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
