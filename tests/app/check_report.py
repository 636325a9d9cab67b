#!/usr/bin/env python3
"""Renders a report in headless Chromium and fails on what a reader would see broken.

usage: check_report.py CHROMIUM REPORT.html SCREENSHOT.png

A copy of the report with a probe script is loaded: the probe records every script error and, once
the page has loaded, every image that did not decode (naturalWidth 0), into a marker element that
--dump-dom prints.  The check fails (exit 1, with what failed) if the page has no figure, a figure
without an image, an image that did not decode or that runs beyond the page's width in a window of
1280 px (cut off), a script error, or if Chromium reports a console error for the page.  The same run screenshots it to SCREENSHOT.png."""
import os
import re
import subprocess
import sys
import tempfile

PROBE_HEAD = """<script>window.__granscale_errors = [];
window.addEventListener('error', function (e) { window.__granscale_errors.push(String(e.message || e.type)); }, true);
</script>"""
PROBE_END = """<script>window.addEventListener('load', function () {
  var broken = 0, cut = 0, images = document.images, width = document.documentElement.clientWidth;
  for (var i = 0; i < images.length; ++i) {
    if (!images[i].complete || images[i].naturalWidth === 0) ++broken;
    if (images[i].getBoundingClientRect().right > width + 1) ++cut;
  }
  var m = document.createElement('div');
  m.id = 'granscale-check';
  m.setAttribute('data-images', String(images.length));
  m.setAttribute('data-broken', String(broken));
  m.setAttribute('data-cut', String(cut));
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
        # one Chromium run loads the probed copy, prints its DOM and takes the screenshot (the probe adds
        # nothing visible); the copy sits beside the report so that what it links resolves alike
        copy = os.path.join(os.path.dirname(os.path.abspath(report)), ".probed_" + os.path.basename(report))
        open(copy, "w", encoding="utf-8").write(probed)
        try:
            run = subprocess.run([chromium] + FLAGS + ["--user-data-dir=" + os.path.join(tmp, "profile"),
                                                       "--window-size=1280,3000", "--virtual-time-budget=20000",
                                                       "--screenshot=" + screenshot, "--dump-dom", "file://" + copy],
                                 capture_output=True, text=True, timeout=120)
        finally:
            os.remove(copy)
    m = re.search(r'<div id="granscale-check" data-images="(\d+)" data-broken="(\d+)" data-cut="(\d+)" '
                  r'data-errors="([^"]*)">', run.stdout)
    if not m:
        problems.append("the page did not finish loading (no probe marker; chromium exit %d: %s)"
                        % (run.returncode, run.stderr.strip()[-300:]))
    else:
        images, broken, cut, errors = int(m.group(1)), int(m.group(2)), int(m.group(3)), m.group(4)
        if images != with_image:
            problems.append(f"{images} images in the page, {with_image} embedded in figures")
        if broken:
            problems.append(f"{broken} of {images} images did not decode")
        if cut:
            problems.append(f"{cut} of {images} images run beyond the page's width (cut off in a 1280 px window)")
        if errors:
            problems.append("script errors: " + errors)
    console = [l for l in run.stderr.splitlines() if "CONSOLE" in l and ("rror" in l or "Uncaught" in l)]
    if console:
        problems.append("console errors: " + " / ".join(console[:3]))
    if not (os.path.exists(screenshot) and os.path.getsize(screenshot) > 10000):
        problems.append("no screenshot (chromium exit %d)" % run.returncode)
    if problems:
        print(report + ": " + "; ".join(problems))
        return 1
    print(f"{report}: {with_image} figures rendered, screenshot {screenshot}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
