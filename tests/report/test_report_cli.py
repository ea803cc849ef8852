#!/usr/bin/python3
"""famcbench report without a browser: what the site holds (the results
JSON unchanged, players whose positions and errors are the decoder's real
output), and every bad input refused with exit 2 and no half-written folder.

Usage: test_report_cli.py FAMCBENCH   (a unittest module; exit 0 = all pass)
"""
import base64
import json
import math
import os
import shutil
import struct
import sys
import tempfile
import unittest
import zlib

import report_fixture as fx

CLI = None


def load_call(path, function):
    """The JSON argument of `function(...)` in a data script of the site."""
    with open(path) as f:
        text = f.read()
    start = text.index(function + "(") + len(function) + 1
    end = text.rindex(");")
    return json.loads(text[start:end])


def unbase64(chunks):
    """The bytes of a data array: base64 strings decoded one by one."""
    return b"".join(base64.b64decode(c) for c in chunks)


def inflate(chunks):
    return zlib.decompress(unbase64(chunks))


def page_positions(enc, V, F, reference=None):
    """viewer.js's reconstruction, in Python: per frame reference + (min + q * step)."""
    raw = unbase64(enc["data"])
    out = [[None] * (3 * V) for _ in range(F)]
    first = 0
    if reference is None:
        out[0] = list(struct.unpack("<%dd" % (3 * V), inflate(enc["frame0"])))
        first = 1
    at = 0
    for f in range(first, F):
        m, s, bits = enc["min"][f], enc["step"][f], enc["bits"][f]
        base = reference[f] if reference is not None else out[f - 1]
        for i in range(3 * V):
            width = bits // 8
            q = int.from_bytes(raw[at:at + width], "little")
            at += width
            out[f][i] = base[i] + (m[i % 3] + q * s[i % 3])
    assert at == len(raw)
    return out


class ReportTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.work = tempfile.mkdtemp(prefix="famc-report-")
        cls.frames, cls.config, cls.results, cls.json = fx.make_results(CLI, cls.work)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.work, ignore_errors=True)

    def report(self, out, *extra, check=True, env=None):
        args = [CLI, "report", self.results, "-o", out] + list(extra)
        if env is None:
            return fx.run(args, check=check)
        import subprocess
        return subprocess.run(args, capture_output=True, text=True, env={**os.environ, **env})

    def no_temporaries(self, parent):
        left = [n for n in os.listdir(parent) if n.startswith(".") and ("rep" in n)]
        self.assertEqual(left, [], "temporary folders left behind")

    def test_site_holds_the_results_and_real_decoder_output(self):
        out = os.path.join(self.work, "site")
        p = self.report(out, "--viewer", "wave/pca:target_kbps=40")
        self.assertIn("3D player(s)", p.stderr)
        for name in ["index.html", "sequence.html", "viewer.html", "report.css", "common.js", "lib/three.min.js",
                     "lib/OrbitControls.js", "lib/chart.min.js", "data/report.js", "data/nav.js", ".famcbench-report"]:
            self.assertTrue(os.path.isfile(os.path.join(out, name)), name)
        data = load_call(os.path.join(out, "data/report.js"), "famcReportLoaded")
        # The pages read the results file as it is.
        self.assertEqual(data["runs"][0]["results"], self.json)
        # A colour per curve, the fixed one for a known coder.
        self.assertEqual(data["colors"]["lift"], "#1f77b4")
        self.assertEqual(sorted(data["colors"]), sorted({p["label"] for p in self.json["points"]}))
        # The asked-for player first, then the defaults (the anchor lift, and the best coder).
        names = [v["name"] for v in data["viewers"]]
        self.assertEqual(names[0], "wave/pca:target_kbps=40")
        self.assertTrue(any(n.startswith("wave/lift:") for n in names[1:]), names)
        # The player's decoded positions are the decoder's: famcbench decode
        # of the same point's stream, within the page's stated rounding.
        v = data["viewers"][0]
        point = self.json["points"][v["point"]]
        self.assertEqual(point["descriptor"], "pca:" + point["descriptor"].split(":", 1)[1])
        decoded, size = fx.decode_point(CLI, self.work, point, "p")
        self.assertEqual(size, point["rate"]["bytes"])
        original = load_call(os.path.join(out, v["original"]), "famcOriginalLoaded")
        player = load_call(os.path.join(out, v["file"]), "famcViewerLoaded")
        V, F = original["vertices"], original["frames"]
        self.assertEqual((V, F), (fx.GRID * fx.GRID, fx.FRAMES))
        orig_page = page_positions(original["positions"], V, F)
        dec_page = page_positions(player["decoded"], V, F, orig_page)
        worst_o = worst_d = 0.0
        sq = 0.0
        for f in range(F):
            for vtx in range(V):
                for k in range(3):
                    worst_o = max(worst_o, abs(orig_page[f][3 * vtx + k] - self.frames[f][vtx][k]))
                    d = dec_page[f][3 * vtx + k] - decoded[f][vtx][k]
                    worst_d = max(worst_d, abs(d))
                    sq += d * d
        rmse = point["distortion"]["rmse"]
        self.assertLess(player["decoded"]["rms_error"], 0.1 * rmse)
        self.assertLess(original["positions"]["rms_error"], 0.1 * rmse)
        # float32 (the PC2) against double: a few ulps of coordinates near 1.
        self.assertLess(math.sqrt(sq / (V * F)), player["decoded"]["rms_error"] + 1e-6)
        self.assertLess(worst_o, 2 * original["positions"]["rms_error"] + 1e-12)
        self.assertGreater(worst_d, 0.0)
        # The heat map: |a - a'| / diag0 x 1000 from the original and the
        # decoder's output, as levels of the colour scale [0, scale_max].
        err = inflate(player["error"]["data"])
        self.assertEqual(len(err), V * F)
        scale = player["error"]["scale_max"]
        diag0 = original["diag0"]
        saturated = 0
        for f in range(F):
            worst = 0.0
            for vtx in range(V):
                want = math.dist(self.frames[f][vtx], decoded[f][vtx]) / diag0 * 1000
                worst = max(worst, want)
                self.assertAlmostEqual(err[f * V + vtx] / 255, min(want, scale) / scale, delta=0.5 / 255 + 1e-4)
                saturated += want >= scale
            self.assertAlmostEqual(player["error"]["frame_max"][f], worst, delta=1e-4 * worst + 1e-9)
        # The scale is the 99th percentile: about 1 % of the vertex-frames saturate.
        self.assertLess(saturated, 0.02 * V * F)

    def test_several_files_compare_namesakes(self):
        out = os.path.join(self.work, "site-two")
        fx.run([CLI, "report", "old=" + self.results, "new=" + self.results, "-o", out, "--no-default-viewers",
                "--viewer", "wave/new/lift:qCoord=8"])
        data = load_call(os.path.join(out, "data/report.js"), "famcReportLoaded")
        self.assertEqual([r["name"] for r in data["runs"]], ["old", "new"])
        self.assertEqual([v["name"] for v in data["viewers"]], ["wave/new/lift:qCoord=8"])
        # Namesakes share a colour; a file against itself is 0 % everywhere.
        self.assertEqual(data["colors"]["old/lift"], data["colors"]["new/lift"])
        table = data["against"]["kg"]
        self.assertEqual(table["mode"], "against")
        cells = [c for s in table["sequences"] for c in s["results"] if "bd_rate_percent" in c]
        self.assertTrue(cells)
        for c in cells:
            self.assertEqual(c["bd_rate_percent"], 0.0, c)
        p = fx.run([CLI, "report", "old=" + self.results, "new=" + self.results, "-o", out,
                    "--viewer", "wave/lift:qCoord=8"], check=False)
        self.assertEqual(p.returncode, 2)
        self.assertIn("wave/old/lift:qCoord=8", p.stderr)

    def test_pages_load_nothing_from_the_network(self):
        out = os.path.join(self.work, "site-offline")
        self.report(out, "--no-default-viewers")
        for name in os.listdir(out):
            if name.endswith(".html") or name.endswith(".js") or name.endswith(".css"):
                with open(os.path.join(out, name)) as f:
                    text = f.read()
                for needle in ('src="http', "src='http", 'href="http', "url(http", "fetch('http", 'import("http'):
                    self.assertNotIn(needle, text, name)

    def test_not_a_results_file(self):
        out = os.path.join(self.work, "bad1")
        p = fx.run([CLI, "report", self.config, "-o", out], check=False)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn(self.config, p.stderr)
        self.assertFalse(os.path.exists(out))
        self.no_temporaries(self.work)

    def test_unknown_viewer_lists_the_valid_points(self):
        out = os.path.join(self.work, "bad2")
        p = self.report(out, "--viewer", "wave/lift:qCoord=5", check=False)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("wave/lift:qCoord=5", p.stderr)
        self.assertIn("wave/lift:qCoord=4", p.stderr)
        self.assertIn("wave/lift:qCoord=8", p.stderr)
        p = self.report(out, "--viewer", "nosuch/pca", check=False)
        self.assertEqual(p.returncode, 2)
        self.assertIn("wave/pca:target_kbps=20", p.stderr)
        self.assertFalse(os.path.exists(out))

    def test_missing_data_says_what_to_run(self):
        work = tempfile.mkdtemp(prefix="famc-report-nodata-")
        try:
            seq = os.path.join(work, "wave")
            fx.write_obj_sequence(seq)
            cfg = os.path.join(work, "c.json")
            with open(cfg, "w") as f:
                json.dump(fx.config(seq), f)
            results = os.path.join(work, "r.json")
            fx.run([CLI, "sweep", cfg, "-o", results, "--filter", "wave/lift", "-q"])
            shutil.rmtree(seq)
            out = os.path.join(work, "site")
            p = fx.run([CLI, "report", results, "-o", out], check=False)
            self.assertEqual(p.returncode, 2, p.stderr)
            self.assertIn("fetch-data.sh", p.stderr)
            self.assertIn(seq, p.stderr)
            self.assertFalse(os.path.exists(out))
            self.no_temporaries(work)
        finally:
            shutil.rmtree(work, ignore_errors=True)

    def test_changed_data_is_refused(self):
        work = tempfile.mkdtemp(prefix="famc-report-changed-")
        try:
            shutil.copytree(os.path.join(self.work, "wave"), os.path.join(work, "wave"))
            with open(self.results) as f:
                r = json.load(f)
            r["config"]["sequences"][0]["path"] = os.path.join(work, "wave")
            results = os.path.join(work, "r.json")
            with open(results, "w") as f:
                json.dump(r, f)
            with open(os.path.join(work, "wave", "frame_0003.obj"), "a") as f:
                f.write("v 9 9 9\n")  # one more vertex: other data
            p = fx.run([CLI, "report", results, "-o", os.path.join(work, "site"), "--viewer", "wave/lift:qCoord=6"],
                       check=False)
            self.assertEqual(p.returncode, 2, p.stderr)
            self.assertFalse(os.path.exists(os.path.join(work, "site")))
        finally:
            shutil.rmtree(work, ignore_errors=True)

    def test_bytes_that_differ_from_the_results_are_refused(self):
        with open(self.results) as f:
            r = json.load(f)
        for p in r["points"]:
            if p["label"] == "lift" and p["swept"]["value"] == 6:
                p["rate"]["bytes"] += 1
                p["rate"]["bytes_by_chunk"]["residual"] += 1
        tampered = os.path.join(self.work, "tampered.json")
        with open(tampered, "w") as f:
            json.dump(r, f)
        out = os.path.join(self.work, "bad3")
        p = fx.run([CLI, "report", tampered, "-o", out, "--viewer", "wave/lift:qCoord=6", "--no-default-viewers"],
                   check=False)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("wave/lift:qCoord=6", p.stderr)
        self.assertIn("other figures", p.stderr)
        self.assertIn("sweep", p.stderr)
        self.assertFalse(os.path.exists(out))

    def test_output_folder_rules(self):
        # A folder of the user's is never replaced.
        mine = os.path.join(self.work, "mine")
        os.makedirs(mine, exist_ok=True)
        with open(os.path.join(mine, "notes.txt"), "w") as f:
            f.write("keep me")
        p = self.report(mine, "--no-default-viewers", check=False)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("did not write", p.stderr)
        self.assertEqual(os.listdir(mine), ["notes.txt"])
        # A file as the output.
        p = self.report(os.path.join(mine, "notes.txt"), check=False)
        self.assertEqual(p.returncode, 2)
        # An earlier report is replaced by a good run, and kept by a failed one.
        rep = os.path.join(self.work, "rep")
        self.report(rep, "--no-default-viewers")
        with open(os.path.join(rep, "data/report.js")) as f:
            before = f.read()
        p = self.report(rep, "--viewer", "wave/nosuch", check=False)
        self.assertEqual(p.returncode, 2)
        with open(os.path.join(rep, "data/report.js")) as f:
            self.assertEqual(f.read(), before)
        self.report(rep, "--no-default-viewers", "--viewer", "wave/lift:qCoord=4")
        self.assertTrue(os.path.isfile(os.path.join(rep, "viewers", "v1.js")))
        self.no_temporaries(self.work)

    def test_missing_library_names_the_package(self):
        out = os.path.join(self.work, "bad4")
        p = self.report(out, "--no-default-viewers", check=False, env={"FAMC_JS_DIR": os.path.join(self.work, "none")})
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("libjs-three", p.stderr)
        self.assertIn("install-deps.sh", p.stderr)
        self.assertFalse(os.path.exists(out))


if __name__ == "__main__":
    CLI = sys.argv.pop(1)
    unittest.main(verbosity=2)
