#!/usr/bin/env python3
"""Render `jointdyn report`'s page in headless Chromium: the console is clean, the DOM has the
report's sections and the screenshot is not blank (ctest report_browser).

Steps
  1. `jointdyn report --data datasets/paper_joint1_step.csv --out T/report.html` (from --source).
  2. A probe page with one `console.log("jointdyn-console-probe")` is rendered the same way; the
     console detector (below) must find that line, so a Chromium that logs nothing (or logs in
     another format) fails the test instead of passing it vacuously.
  3. chromium --headless ... --enable-logging=stderr --v=0 --dump-dom file://T/report.html: the DOM
     must hold every section id of the page (SECTIONS below) and no page console line.
  4. the same with --screenshot=T/shot.png --window-size=1200,3000: no page console line, and the
     PNG (decoded here with zlib, no PIL) must have enough non-white pixels overall and in its top
     band (the verdicts a reader sees first).

Which stderr lines are the page's console output
  Chromium's logging prefix is "[PID:TID:MMDD/HHMMSS.micro:LEVEL:FILE(LINE)] ". A console message
  of the page is logged with FILE = "CONSOLE": Chromium 156 (Debian 12) writes
  "[487:487:1215/074736.501990:INFO:CONSOLE:1] "msg", source: file:///.../probe.html (1)", older
  ones ":INFO:CONSOLE(1)]"; the level is INFO for console.log, WARNING / ERROR for console.warn /
  console.error and uncaught exceptions, VERBOSEn for debug. Exactly the stderr lines matching
  CONSOLE_RE (either form, any level) are counted as page console output. Everything else on stderr is Chromium's
  own noise and is ignored: the Debian wrapper's "/usr/bin/chromium: 9: [: ...: unexpected
  operator", dbus / GPU / sandbox / fontconfig messages ("Failed to connect to the bus", "Fontconfig
  error", ":ERROR:bus.cc", ":ERROR:viz_main_impl.cc", ...), and "N bytes written to file" from
  --screenshot. A page that fails to load a resource (file:// or network) gets a CONSOLE line too,
  so an external reference would fail here as well as in the C++ self-containment test.

Chromium missing: the test FAILS (exit 1) and says to run scripts/setup, which installs it.
"""
import argparse
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import zlib

SECTIONS = ["summary", "verdict-identifiability", "verdict-margins", "verdict-design", "run", "fit",
            "parameters", "correlation", "bode-fitted", "design-fitted", "parameters-table", "correlation-table",
            "margins-fitted", "constraints-fitted", "bode-magnitude-fitted", "bode-phase-fitted",
            "design-map-fitted"]
CONSOLE_RE = re.compile(r":(?:INFO|WARNING|ERROR|FATAL|VERBOSE\d*):CONSOLE(?:\(\d+\)|:\d+)\]")
PROBE = "jointdyn-console-probe"


def chromium_binary():
    for name in [os.environ.get("JOINTDYN_CHROMIUM", ""), "chromium", "chromium-browser", "google-chrome"]:
        if name and shutil.which(name):
            return shutil.which(name)
    return None


def run_chromium(chrome, url, extra, workdir):
    profile = tempfile.mkdtemp(prefix="chromium-profile-", dir=workdir)
    cmd = [chrome, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
           "--disable-background-networking", "--disable-component-update", "--disable-sync",
           "--user-data-dir=" + profile, "--enable-logging=stderr", "--v=0"] + extra + [url]
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=180, cwd=workdir)
    return p.returncode, p.stdout.decode("utf-8", "replace"), p.stderr.decode("utf-8", "replace")


def console_lines(stderr):
    return [l for l in stderr.splitlines() if CONSOLE_RE.search(l)]


def png_pixels(path):
    """(width, height, rows of RGB tuples) of an 8-bit RGB/RGBA non-interlaced PNG."""
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(path + ": not a PNG")
    pos, idat, w = 8, b"", 0
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or ctype not in (2, 6) or interlace:
                raise ValueError("unsupported PNG: depth %d, colour type %d, interlace %d" % (depth, ctype, interlace))
            bpp = 3 if ctype == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw = zlib.decompress(idat)
    stride, rows, prev = w * bpp, [], bytearray(w * bpp)
    for y in range(h):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if f == 1: line[i] = (line[i] + a) & 255
            elif f == 2: line[i] = (line[i] + b) & 255
            elif f == 3: line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(line)
        prev = line
    return w, h, bpp, rows


def non_white_fraction(w, bpp, rows, y0, y1, step=3):
    n = tot = 0
    for y in range(y0, y1, step):
        r = rows[y]
        for x in range(0, w, step):
            i = x * bpp
            tot += 1
            if r[i] < 235 or r[i + 1] < 235 or r[i + 2] < 235:
                n += 1
    return n / max(1, tot)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("--source", required=True)
    a = ap.parse_args()
    failures = []
    chrome = chromium_binary()
    if not chrome:
        print("FAIL: chromium not found (install it with scripts/setup, which lists the Debian package chromium)")
        return 1
    work = tempfile.mkdtemp(prefix="jointdyn_browser_")
    report = os.path.join(work, "report.html")
    p = subprocess.run([a.bin, "report", "--data", "datasets/paper_joint1_step.csv", "--out", report, "-q"],
                       cwd=a.source, stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=300)
    if p.returncode != 0 or not os.path.exists(report):
        print("FAIL: jointdyn report exited %d: %s" % (p.returncode, p.stderr.decode()))
        return 1
    print(p.stdout.decode().strip())

    probe = os.path.join(work, "probe.html")
    with open(probe, "w") as f:
        f.write('<!DOCTYPE html><html><body><p>probe</p><script>console.log("%s")</script></body></html>' % PROBE)
    _, _, err = run_chromium(chrome, "file://" + probe, ["--dump-dom"], work)
    if not any(PROBE in l for l in console_lines(err)):
        failures.append("the console detector did not see the probe page's console.log; stderr was:\n" + err[-2000:])

    rc, dom, err = run_chromium(chrome, "file://" + report, ["--dump-dom"], work)
    if rc != 0:
        failures.append("chromium --dump-dom exited %d:\n%s" % (rc, err[-2000:]))
    for c in console_lines(err):
        failures.append("page console output (--dump-dom): " + c)
    for s in SECTIONS:
        if 'id="%s"' % s not in dom:
            failures.append("DOM has no element with id=%s" % s)
    if dom.count("<svg") < 6:
        failures.append("DOM holds %d <svg> charts, expected at least 6" % dom.count("<svg"))

    shot = os.path.join(work, "shot.png")
    rc, _, err = run_chromium(chrome, "file://" + report, ["--screenshot=" + shot, "--window-size=1200,3000"], work)
    for c in console_lines(err):
        failures.append("page console output (--screenshot): " + c)
    if rc != 0 or not os.path.exists(shot):
        failures.append("chromium --screenshot exited %d, no %s:\n%s" % (rc, shot, err[-2000:]))
    else:
        w, h, bpp, rows = png_pixels(shot)
        whole = non_white_fraction(w, bpp, rows, 0, h)
        top = non_white_fraction(w, bpp, rows, 0, min(h, 400), 2)
        print("screenshot %s: %dx%d, non-white %.1f %% overall, %.1f %% in the top 400 px" % (shot, w, h, 100 * whole, 100 * top))
        if whole < 0.03:
            failures.append("screenshot is blank: %.2f %% non-white pixels" % (100 * whole))
        if top < 0.03:
            failures.append("the top of the page (the verdicts) is blank: %.2f %% non-white" % (100 * top))
    for f in failures:
        print("FAIL: " + f)
    print("report_browser: %s (page in %s)" % ("FAILED" if failures else "ok", work))
    if not failures and not os.environ.get("JOINTDYN_KEEP_BROWSER_OUTPUT"):
        shutil.rmtree(work, ignore_errors=True)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
