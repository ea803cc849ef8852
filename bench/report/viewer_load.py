#!/usr/bin/python3
"""How fast a `famcbench report` 3D player loads and plays in headless
Chromium (issue 20: a 400-frame, 3000-vertex sequence loads in under 2 s and
plays at the animation's fps). A benchmark, not a test: run it on an idle
machine and quote what it prints.

Opens REPORT/viewer.html?v=ID RUNS times in a fresh page, each time through
another symbolic link to REPORT (so another address: nothing the browser
cached of an earlier load, compiled scripts included, is used), and reports:
  load      ms from the navigation's start to the first rendered frame
            (famcViewer.loadMs: data scripts read, positions and errors
            decoded, meshes built), and its stages;
  playback  over SECONDS of play: the animation frames the clock advanced
            per second (the player's fps), the distinct frames drawn per
            second, and the renders per second.

Usage: viewer_load.py REPORT_DIR [--viewer v1] [--runs 5] [--seconds 10]
       [--window 1400x1000] [--cold]
  --cold   a fresh browser for every load (what opening the report first
           costs: process start, the GPU process, cold caches); default one
           browser, a fresh page per load.
Needs Debian's chromium, chromium-driver and python3-selenium
(scripts/install-deps.sh).
"""
import argparse
import json
import os
import statistics
import sys
import tempfile
import time

from selenium import webdriver
from selenium.webdriver.chrome.service import Service


def browser(window):
    options = webdriver.ChromeOptions()
    for arg in ("--headless=new", "--no-sandbox", "--disable-dev-shm-usage", "--enable-unsafe-swiftshader",
                "--use-angle=swiftshader", "--window-size=" + window.replace("x", ",")):
        options.add_argument(arg)
    options.binary_location = "/usr/bin/chromium"
    return webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=options)


def wait_ready(driver, seconds=60):
    end = time.time() + seconds
    while time.time() < end:
        if driver.execute_script("return !!(window.famcViewer && window.famcViewer.ready)"):
            return
        time.sleep(0.02)
    raise SystemExit("viewer_load.py: error: the player did not become ready in %d s" % seconds)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("report")
    parser.add_argument("--viewer", default="v1")
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--seconds", type=float, default=10.0)
    parser.add_argument("--window", default="1400x1000")
    parser.add_argument("--cold", action="store_true")
    args = parser.parse_args(argv)
    links = tempfile.mkdtemp(prefix="viewer-load-")
    report = os.path.abspath(args.report)
    urls = []
    for i in range(args.runs):
        os.symlink(report, os.path.join(links, "report-%d" % i))
        urls.append("file://%s/report-%d/viewer.html?v=%s" % (links, i, args.viewer))
    driver = browser(args.window)
    try:
        loads, stages = [], []
        for url in urls:
            if args.cold:
                driver.quit()
                driver = browser(args.window)
            driver.get("about:blank")
            driver.get(url)
            wait_ready(driver)
            loads.append(driver.execute_script("return famcViewer.loadMs"))
            stages.append(driver.execute_script("return famcViewer.marks"))
        info = driver.execute_script(
            "return {name: document.getElementById('title').textContent, frames: famcViewer.frames(), fps: famcViewer.fps(),"
            " subtitle: document.getElementById('subtitle').textContent,"
            " canvas: [document.querySelector('#stage canvas').width, document.querySelector('#stage canvas').height]}")
        # Playback, from frame 0.
        driver.execute_script("famcViewer.setFrame(0); famcViewer.setPlaying(true)")
        time.sleep(0.5)
        a = driver.execute_script("return [famcViewer.frame(), famcViewer.framesShown(), famcViewer.renders(), performance.now()]")
        # Sample the clock often enough to count wrap-arounds of the frame index.
        advanced, last = 0, a[0]
        end = time.time() + args.seconds
        while time.time() < end:
            time.sleep(0.25)
            f = driver.execute_script("return famcViewer.frame()")
            advanced += (f - last) % info["frames"]
            last = f
        b = driver.execute_script("return [famcViewer.frame(), famcViewer.framesShown(), famcViewer.renders(), performance.now()]")
        dt = (b[3] - a[3]) / 1000
        result = {
            "viewer": info["name"], "sequence": info["subtitle"], "canvas_px": info["canvas"],
            "load_ms": {"median": statistics.median(loads), "min": min(loads), "max": max(loads), "runs": loads},
            "load_stages_ms_last_run": stages[-1],
            "playback": {"animation_fps": info["fps"], "seconds": round(dt, 2),
                         "clock_frames_per_s": advanced / dt,
                         "drawn_frames_per_s": (b[1] - a[1]) / dt, "renders_per_s": (b[2] - a[2]) / dt},
        }
    finally:
        driver.quit()
        for i in range(args.runs):
            os.unlink(os.path.join(links, "report-%d" % i))
        os.rmdir(links)
    print(json.dumps(result, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
