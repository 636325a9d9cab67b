"""The page of every granscale report: figures as embedded PNG, number formats, the style, the
parameters and provenance footer, words for entries and keys.  matplotlib draws off screen."""
import base64
import html
import io
import json
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

COLOURS = ["tab:red", "tab:blue", "tab:green", "tab:purple", "tab:orange", "tab:brown"]


def figure_png(fig, dpi=100):
    """The figure as base64 PNG text, closed after."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=dpi, bbox_inches="tight")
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


def percent(x, digits=1):
    """A relative figure as per cent ('16.1'), or 'n/a' where there is none (JSON null)."""
    return "n/a" if x is None else f"{100 * x:.{digits}f}"


def text(value):
    return value.decode() if isinstance(value, bytes) else str(value)


def band(ax, y, mean, error, label, colour="k"):
    """The mean as a line wherever it is finite, and its error band where the error is too (a mean
    without an error, e.g. from fewer than three runs, is still drawn)."""
    shown = np.isfinite(mean)
    ax.plot(y[shown], mean[shown], color=colour, lw=1.2, label=label)
    ok = shown & np.isfinite(error)
    ax.fill_between(y[ok], (mean - error)[ok], (mean + error)[ok], color=colour, alpha=0.25, lw=0)


STYLE = """<style>body{font-family:sans-serif;max-width:1300px;margin:auto;padding:1em}
table{border-collapse:collapse;margin:0.5em 0;font-size:0.9em}td,th{border:1px solid #bbb;padding:3px 7px;
text-align:left}th{background:#eee}.pass{background:#d9f2d9}.fail{background:#f7d4d4}figure{margin:1em 0}figure img{max-width:100%;height:auto}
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


def in_words(name):
    """A parameter entry or a summary key as words for an axis or a title: 'Particles/Restitution' ->
    'restitution', 'Floor/Kind' -> 'floor kind', 'haff_slope' -> 'haff slope'."""
    parts = str(name).split("/")
    last = parts[-1]
    if len(parts) > 1 and parts[-2].lower() in ("floor", "lid", "thermal wall"):
        return f"{parts[-2].lower()} {last.lower()}"  # 'Floor/Kind' -> 'floor kind': whose kind
    return (last.lower() if len(parts) > 1 else last).replace("_", " ")
