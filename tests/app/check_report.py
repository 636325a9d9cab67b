#!/usr/bin/env python3
"""Renders a report in headless Chromium and fails on what a reader would see broken.

usage: check_report.py CHROMIUM REPORT.html SCREENSHOT.png

A copy of the report with a probe script is loaded: the probe records every script error and, once
the page has loaded, every image that did not decode (naturalWidth 0), into a marker element that
--dump-dom prints.  The check fails (exit 1, with what failed) if the page has no figure, a figure
without an image, an image that did not decode, a script error, or if Chromium reports a console
error for the page.  The report itself is then screenshotted to SCREENSHOT.png."""
import os
import re
import subprocess
import sys
import tempfile

PROBE_HEAD = """<script>window.__granscale_errors = [];
window.addEventListener('error', function (e) { window.__granscale_errors.push(String(e.message || e.type)); }, true);
</script>"""
PROBE_END = """<script>window.addEventListener('load', function () {
  var broken = 0, images = document.images;
  for (var i = 0; i < images.length; ++i) if (!images[i].complete || images[i].naturalWidth === 0) ++broken;
  var m = document.createElement('div');
  m.id = 'granscale-check';
  m.setAttribute('data-images', String(images.length));
  m.setAttribute('data-broken', String(broken));
  m.setAttribute('data-errors', window.__granscale_errors.join(' | '));
  document.body.appendChild(m);
});</script>"""

FLAGS = ["--headless=new", "--no-sandbox", "--disable-gpu", "--hide-scrollbars", "--no-first-run",
         "--disable-extensions", "--enable-logging=stderr", "--v=0"]


def main():
    chromium, report, screenshot = sys.argv[1:4]
    text = open(report, encoding="utf-8").read()
    problems = []
    figures = len(re.findall(r"<figure>", text))
    with_image = len(re.findall(r"<figure><img src=\"data:image/png;base64,[A-Za-z0-9+/=]{100,}\">", text))
    if figures == 0:
        problems.append("no figure")
    if with_image != figures:
        problems.append(f"{figures - with_image} of {figures} figures without an embedded image")
    probed = text.replace("<head>", "<head>" + PROBE_HEAD, 1).replace("</body>", PROBE_END + "</body>", 1)
    if probed == text:
        problems.append("no <head> or </body> to probe")
    with tempfile.TemporaryDirectory() as tmp:
        copy = os.path.join(tmp, "probed.html")
        open(copy, "w", encoding="utf-8").write(probed)
        run = subprocess.run([chromium] + FLAGS + ["--user-data-dir=" + os.path.join(tmp, "profile"),
                                                   "--virtual-time-budget=20000", "--dump-dom", "file://" + copy],
                             capture_output=True, text=True, timeout=120)
    m = re.search(r'<div id="granscale-check" data-images="(\d+)" data-broken="(\d+)" data-errors="([^"]*)">', run.stdout)
    if not m:
        problems.append("the page did not finish loading (no probe marker; chromium exit %d: %s)"
                        % (run.returncode, run.stderr.strip()[-300:]))
    else:
        images, broken, errors = int(m.group(1)), int(m.group(2)), m.group(3)
        if images != with_image:
            problems.append(f"{images} images in the page, {with_image} embedded in figures")
        if broken:
            problems.append(f"{broken} of {images} images did not decode")
        if errors:
            problems.append("script errors: " + errors)
    console = [l for l in run.stderr.splitlines() if "CONSOLE" in l and ("rror" in l or "Uncaught" in l)]
    if console:
        problems.append("console errors: " + " / ".join(console[:3]))
    with tempfile.TemporaryDirectory() as tmp:
        shot = subprocess.run([chromium] + FLAGS + ["--user-data-dir=" + os.path.join(tmp, "profile"),
                                                    "--window-size=1280,3000", "--screenshot=" + screenshot,
                                                    "file://" + os.path.abspath(report)],
                              capture_output=True, text=True, timeout=120)
    if not (os.path.exists(screenshot) and os.path.getsize(screenshot) > 10000):
        problems.append("no screenshot (chromium exit %d)" % shot.returncode)
    if problems:
        print(report + ": " + "; ".join(problems))
        return 1
    print(f"{report}: {with_image} figures rendered, screenshot {screenshot}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
