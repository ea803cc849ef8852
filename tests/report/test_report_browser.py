#!/usr/bin/python3
"""famcbench report in a real browser: Debian's headless Chromium through
chromedriver and python3-selenium, on a report of a small sweep.

Checks: no console errors on any page; each RD plot has one trace per
curve with the results file's point count, and every point it draws is the
JSON's figure; hovering a point shows its descriptor; clicking it opens its
player; the player's canvas renders non-blank pixels that change when the
frame slider moves (driven by the keyboard); the heat map's colour at a
vertex is that vertex's error on the stated colour scale, the error
computed here from the original and `famcbench decode` of the same stream.
Screenshots of the index, a sequence page and a player go to
$FAMC_REPORT_SCREENSHOTS (default: screenshots/ beside the build's test
folder), not into the source tree.

Usage: test_report_browser.py FAMCBENCH
"""
import json
import math
import os
import shutil
import sys
import tempfile
import time
import unittest

from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.by import By
from selenium.webdriver.common.keys import Keys

import report_fixture as fx

CLI = None
VIEWER = "wave/pca:target_kbps=40"


def start_browser():
    options = webdriver.ChromeOptions()
    for arg in ("--headless=new", "--no-sandbox", "--disable-dev-shm-usage", "--enable-unsafe-swiftshader",
                "--use-angle=swiftshader", "--window-size=1400,1000"):
        options.add_argument(arg)
    options.binary_location = "/usr/bin/chromium"
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    return webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=options)


class BrowserTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.work = tempfile.mkdtemp(prefix="famc-report-browser-")
        cls.frames, cls.config, cls.results, cls.json = fx.make_results(CLI, cls.work)
        cls.site = os.path.join(cls.work, "site")
        fx.run([CLI, "report", cls.results, "-o", cls.site, "--viewer", VIEWER])
        cls.shots = os.environ.get("FAMC_REPORT_SCREENSHOTS", os.path.join(os.getcwd(), "screenshots"))
        os.makedirs(cls.shots, exist_ok=True)
        cls.driver = start_browser()

    @classmethod
    def tearDownClass(cls):
        cls.driver.quit()
        shutil.rmtree(cls.work, ignore_errors=True)

    def open(self, page):
        self.driver.get_log("browser")  # drop what earlier pages logged
        self.driver.get("file://" + os.path.join(self.site, page))

    def assert_no_console_errors(self):
        errors = [e for e in self.driver.get_log("browser") if e["level"] == "SEVERE"]
        self.assertEqual(errors, [])

    def wait(self, script, seconds=20):
        end = time.time() + seconds
        while time.time() < end:
            value = self.driver.execute_script("return !!(function () { " + script + " })()")
            if value:
                return value
            time.sleep(0.1)
        self.fail("timed out waiting for: " + script)

    def curves(self, pred=lambda p: True):
        """label -> the JSON's points of that curve (coder none aside)."""
        out = {}
        for i, p in enumerate(self.json["points"]):
            if p["coder"] != "none" and pred(p):
                out.setdefault(p["label"], []).append((i, p))
        return out

    def test_index(self):
        self.open("index.html")
        self.wait("return document.querySelectorAll('table').length >= 3")
        text = self.driver.find_element(By.TAG_NAME, "main").text
        for p in self.json["points"]:
            self.assertIn(p["label"], text)
        self.assertIn(self.json["provenance"]["git_commit"], text)
        self.assertIn("BD-rate", text)
        self.assertIn(VIEWER, text)
        self.driver.save_screenshot(os.path.join(self.shots, "report_index.png"))
        self.assert_no_console_errors()

    def test_rd_plots_show_the_json_figures(self):
        self.open("sequence.html?s=wave")
        self.wait("return window.famcCharts && window.famcCharts.rd_kg")
        for chart, rate, metric in (("rd_kg", "kbps", "kg"), ("rd_da_vertex", "kbps", "da_vertex")):
            shown = self.driver.execute_script(
                "return famcCharts[arguments[0]].data.datasets.map(d => [d.label, d.data.map(p => [p.x, p.y, p.ref.index])])",
                chart)
            want = self.curves()
            self.assertEqual(sorted(label for label, _ in shown), sorted(want), chart)
            for label, points in shown:
                self.assertEqual(len(points), len(want[label]), label)
                for x, y, index in points:
                    p = self.json["points"][index]
                    self.assertEqual(p["label"], label)
                    self.assertEqual(x, p["rate"][rate])
                    self.assertEqual(y, p["distortion"][metric])
        # The other charts: side-information share, encode time, decode time.
        for chart, figure in (("encode", lambda p: p["timings"]["encode_seconds"]["median"]),
                              ("decode", lambda p: p["timings"]["decode_seconds"]["median"])):
            shown = self.driver.execute_script(
                "return famcCharts[arguments[0]].data.datasets.flatMap(d => d.data.map(p => [p.x, p.y, p.ref.index]))", chart)
            self.assertEqual(len(shown), sum(len(v) for v in self.curves().values()))
            for x, y, index in shown:
                p = self.json["points"][index]
                self.assertEqual((x, y), (p["rate"]["kbps"], figure(p)))
        shown = self.driver.execute_script(
            "return famcCharts.chunks.data.datasets.flatMap(d => d.data.map(p => [p.y, p.ref.index]))")
        self.assertTrue(shown)
        for y, index in shown:
            b = self.json["points"][index]["rate"]["bytes_by_chunk"]
            side = sum(b[k] for k in ("global_motion", "partition", "affine", "weights"))
            total = self.json["points"][index]["rate"]["bytes"] - b["frame0"]
            self.assertAlmostEqual(y, 100 * side / total, places=12)
        # Rate control: pca's targets against the kbps reached.
        shown = self.driver.execute_script(
            "return famcCharts.rate_control.data.datasets.filter(d => d.label === 'pca').flatMap(d => d.data.map(p => [p.x, p.y, p.ref.index]))")
        self.assertEqual(len(shown), len(self.curves()["pca"]))
        for x, y, index in shown:
            p = self.json["points"][index]
            self.assertEqual((x, y), (p["swept"]["value"], p["rate"]["kbps"]))
        # The per-frame plot of the chosen point: its per_frame_rmse / diag0.
        chosen = self.driver.execute_script(
            "const q = pointsOf('wave')[Number(document.getElementById('frame-point').value)]; return q.index")
        series = next(e for e in self.json["per_frame"]
                      if e["descriptor"] == self.json["points"][chosen]["descriptor"])["per_frame_rmse"]
        shown = self.driver.execute_script("return famcCharts.per_frame.data.datasets[0].data.map(p => [p.x, p.y])")
        diag0 = self.json["sequences"][0]["diag0"]
        self.assertEqual(shown, [[f, v / diag0] for f, v in enumerate(series)])
        # The rate axis with frame 0.
        self.driver.find_element(By.CSS_SELECTOR, "#rate-axis option[value=kbps_with_frame0]").click()
        shown = self.driver.execute_script(
            "return famcCharts.rd_kg.data.datasets.flatMap(d => d.data.map(p => [p.x, p.ref.index]))")
        for x, index in shown:
            self.assertEqual(x, self.json["points"][index]["rate"]["kbps_with_frame0"])
        self.driver.save_screenshot(os.path.join(self.shots, "report_sequence.png"))
        self.assert_no_console_errors()

    def test_hover_shows_the_descriptor_and_click_opens_the_player(self):
        self.open("sequence.html?s=wave")
        self.wait("return window.famcCharts && window.famcCharts.rd_kg")
        # The pixel of the player's point on the kg plot (asked again on each
        # try: a responsive chart may still be settling its layout).
        viewer_point = next(i for i, p in enumerate(self.json["points"])
                            if p["label"] == "pca" and p["swept"]["value"] == 40)
        canvas = self.driver.find_element(By.ID, "chart-rd-kg")
        self.driver.execute_script("arguments[0].scrollIntoView({block: 'center'})", canvas)
        tooltip = self.driver.find_element(By.ID, "tooltip")
        for attempt in range(5):
            where = self.driver.execute_script("""
                const c = famcCharts.rd_kg;
                for (let d = 0; d < c.data.datasets.length; d++)
                  for (let k = 0; k < c.data.datasets[d].data.length; k++)
                    if (c.data.datasets[d].data[k].ref.index === arguments[0]) {
                      const e = c.getDatasetMeta(d).data[k];
                      const r = c.canvas.getBoundingClientRect();
                      return [e.x, e.y, r.width, r.height];
                    }
                return null;""", viewer_point)
            self.assertIsNotNone(where)
            x, y, w, h = where
            ActionChains(self.driver).move_to_element_with_offset(canvas, int(x - w / 2), int(y - h / 2)).perform()
            time.sleep(0.2)
            if tooltip.is_displayed() and self.json["points"][viewer_point]["descriptor"] in tooltip.text:
                break
        self.assertIn(self.json["points"][viewer_point]["descriptor"], tooltip.text)
        self.assertIn("residual", tooltip.text)
        self.assertIn("encode", tooltip.text)
        self.assertIn("open its 3D player", tooltip.text)
        ActionChains(self.driver).move_to_element_with_offset(canvas, int(x - w / 2), int(y - h / 2)).click().perform()
        self.wait("return window.location.href.indexOf('viewer.html') >= 0", 5)
        self.wait("return window.famcViewer && window.famcViewer.ready")
        self.assertEqual(self.driver.find_element(By.ID, "title").text, VIEWER)
        self.assert_no_console_errors()

    def test_player_renders_and_its_heat_map_is_the_error(self):
        self.open("viewer.html?v=v1")
        self.wait("return window.famcViewer && window.famcViewer.ready")
        self.assertEqual(self.driver.find_element(By.ID, "title").text, VIEWER)
        drv = self.driver
        self.assertEqual(drv.execute_script("return famcViewer.frames()"), fx.FRAMES)
        drv.execute_script("famcViewer.setPlaying(false); famcViewer.setFrame(0)")
        before = drv.execute_script("return famcViewer.readCanvas()")
        self.assertGreater(before["painted"], 0.02 * before["width"] * before["height"], "blank canvas")
        # The slider, driven from the keyboard as a user would.
        slider = drv.find_element(By.ID, "frame")
        slider.send_keys(Keys.ARROW_RIGHT * 12)
        self.assertEqual(drv.execute_script("return famcViewer.frame()"), 12)
        self.assertEqual(slider.get_attribute("value"), "12")
        after = drv.execute_script("return famcViewer.readCanvas()")
        self.assertGreater(after["painted"], 0)
        self.assertNotEqual(after["digest"], before["digest"], "the frame slider changed nothing on the canvas")
        drv.save_screenshot(os.path.join(self.shots, "report_viewer.png"))

        # The error of each vertex, computed here: the original frames and
        # famcbench decode of the same point's stream.
        point = next(p for p in self.json["points"] if p["label"] == "pca" and p["swept"]["value"] == 40)
        decoded, _ = fx.decode_point(CLI, self.work, point, "v")
        diag0 = self.json["sequences"][0]["diag0"]
        stops = drv.execute_script("return famcViewer.stops")
        scale_max = drv.execute_script("return famcViewer.scaleMax()")
        # The stated scale is the one the page uses.
        label = drv.find_element(By.ID, "scale-max").text
        self.assertIn("‰ of diag0", label)
        self.assertAlmostEqual(float(label.split()[0]), scale_max, delta=abs(scale_max) * 1e-3)

        def expected(err):
            u = min(1.0, max(0.0, err / scale_max))
            k = 0
            while k < len(stops) - 2 and u > stops[k + 1][0]:
                k += 1
            (t0, c0), (t1, c1) = stops[k], stops[k + 1]
            w = (u - t0) / (t1 - t0)
            return [(c0[j] + w * (c1[j] - c0[j])) / 255 for j in range(3)]

        V = fx.GRID * fx.GRID
        for f in (12, 25):
            drv.execute_script("famcViewer.setFrame(arguments[0])", f)
            colors = drv.execute_script("return Array.from({length: arguments[0]}, (_, v) => famcViewer.vertexColor(v))", V)
            for v in range(V):
                err = math.dist(self.frames[f][v], decoded[f][v]) / diag0 * 1000
                got = colors[v]
                for j in range(3):
                    self.assertAlmostEqual(got[j], expected(err)[j], delta=2 / 255, msg="frame %d vertex %d" % (f, v))
        # And on the screen: unlit, the pixel under the front-most vertex
        # of the decoded mesh has that vertex's colour.
        drv.find_element(By.ID, "shading").click()
        drv.execute_script("famcViewer.setFrame(25)")
        proj = drv.execute_script("return Array.from({length: arguments[0]}, (_, v) => famcViewer.projectVertex(v))", V)
        # Interior vertices only: the pixel at a boundary vertex may be outside the mesh.
        interior = [j * fx.GRID + i for j in range(1, fx.GRID - 1) for i in range(1, fx.GRID - 1)]
        front = min(interior, key=lambda v: proj[v]["z"])
        px = drv.execute_script("return famcViewer.pixelAt(arguments[0], arguments[1])", proj[front]["x"], proj[front]["y"])
        want = [255 * c for c in expected(math.dist(self.frames[25][front], decoded[25][front]) / diag0 * 1000)]
        for j in range(3):
            self.assertAlmostEqual(px[j], want[j], delta=40, msg="pixel of vertex %d" % front)
        # The per-frame error curve (Chart.js loaded on demand): the JSON's
        # per-frame RMSE over diag0, the current frame marked.
        drv.find_element(By.ID, "show-curve").click()
        self.wait("return famcViewer.curveData() !== null", 10)
        series = next(e for e in self.json["per_frame"] if e["descriptor"] == point["descriptor"])["per_frame_rmse"]
        self.assertEqual(drv.execute_script("return famcViewer.curveData()"), [[f, v / diag0] for f, v in enumerate(series)])
        drv.execute_script("famcViewer.setFrame(7)")
        self.assertEqual(drv.execute_script("return famcViewer.curveMarker()"), [7, 7])
        # Play runs the animation's clock.
        drv.execute_script("famcViewer.setPlaying(true)")
        f0 = drv.execute_script("return [famcViewer.framesShown(), performance.now()]")
        time.sleep(1.0)
        f1 = drv.execute_script("return [famcViewer.framesShown(), performance.now()]")
        self.assertGreater(f1[0] - f0[0], 5, "the player does not play")
        self.assert_no_console_errors()


if __name__ == "__main__":
    CLI = sys.argv.pop(1)
    unittest.main(verbosity=2)
