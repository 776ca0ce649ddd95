"""wetgran.Client against a real wgserverd: a tiny sweep submitted, waited for and exported, and sigma_a refitted
in Python from the export and compared with GET /v1/fits."""

import csv
import io
import math
import unittest
import urllib.parse

import wetgran
from daemon import Daemon

try:
    import pandas
except ImportError:
    pandas = None

# A tiny sweep: 3 shear rates x 3 seeds of a 56-disk box, well under a second per run.
GRID = dict(phi=0.7, eps=0.05, L=8, shear_rate=[0.05, 0.1, 0.2], seeds=3, strain=1.5, strain_skip=0.5, snapshots=6)
# The tiny box is far from uniform shear at the default threshold 0.3 (no snapshot passes); at 0.6 some
# snapshots pass and some do not, and every shear rate keeps runs with accepted snapshots to be fitted.
ANALYSIS = dict(threshold=0.6, bootstrap=0)


def refit_sigma_a(rows, stress="stress_xy"):
    """sigma_a as the service computes it (common/src/analysis: aggregate.cpp, arrest_fit.cpp,
    flow_curve_fit.cpp): the mean of `stress` over the accepted snapshots of each run; per shear rate the
    mean over the runs with an accepted snapshot and its standard error sqrt(sum (x - mean)^2 / (n - 1) / n);
    weighted least squares sigma = a + b gamma_dot^2 with weights 1 / stderr^2. Returns (a, a_err, runs used)."""
    runs = {}
    for r in rows:
        if r["accepted"]:
            runs.setdefault(r["run_id"], (r["shear_rate"], []))[1].append(r[stress])
    by_rate = {}
    for rate, values in runs.values():
        by_rate.setdefault(rate, []).append(sum(values) / len(values))
    S = Sx = Sxx = Sy = Sxy = 0.0
    for rate, means in by_rate.items():
        n = len(means)
        mean = sum(means) / n
        err = math.sqrt(sum((x - mean) ** 2 for x in means) / (n - 1) / n)
        w, x = 1.0 / err ** 2, rate ** 2
        S, Sx, Sxx, Sy, Sxy = S + w, Sx + w * x, Sxx + w * x * x, Sy + w * mean, Sxy + w * x * mean
    det = S * Sxx - Sx * Sx
    return (Sxx * Sy - Sx * Sxy) / det, math.sqrt(Sxx / det), len(runs)


ID_COLUMNS = ("run_id", "sweep_id", "parent", "superseded_by")


def typed(name, cell):
    """A CSV cell of column `name` of the export as its JSON value: empty -> None, an id as text, true/false ->
    bool, a number -> float."""
    if cell == "":
        return None
    if name in ID_COLUMNS:
        return cell
    if cell in ("true", "false"):
        return cell == "true"
    try:
        return float(cell)
    except ValueError:
        return cell


class ClientTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.daemon = Daemon(workers=2)
        cls.client = wetgran.Client(cls.daemon.url)
        cls.sweep = cls.client.sweep(**GRID)
        cls.done = cls.client.wait(cls.sweep["id"], progress=False, timeout=120, poll=0.2)

    @classmethod
    def tearDownClass(cls):
        cls.daemon.stop()

    def test_health_and_wait(self):
        self.assertEqual(self.client.health()["status"], "ok")
        self.assertTrue(self.done["finished"])
        self.assertEqual(self.done["counts"]["done"], 9)
        ids = [r["id"] for r in self.done["runs"]]
        records = self.client.wait(ids, progress=False, timeout=10)
        self.assertEqual(sorted(r["state"] for r in records), ["done"] * 9)
        self.assertEqual(self.client.run(ids[0])["id"], ids[0])

    def test_export_rows(self):
        rows = self.client.export(sweep=self.sweep["id"], **ANALYSIS)
        self.assertEqual(len(rows), 9 * GRID["snapshots"])
        self.assertEqual({r["run_id"] for r in rows}, {r["id"] for r in self.done["runs"]})
        self.assertEqual({r["sweep_id"] for r in rows}, {self.sweep["id"]})
        self.assertEqual(sorted({r["shear_rate"] for r in rows}), GRID["shear_rate"])
        self.assertEqual(sorted({r["seed"] for r in rows}), [1, 2, 3])
        flags = [r["accepted"] for r in rows]
        self.assertIn(True, flags)
        self.assertIn(False, flags)
        per_run = self.client.export(sweep=self.sweep["id"], per="run", **ANALYSIS)
        self.assertEqual(len(per_run), 9)
        self.assertEqual(sum(r["accepted"] for r in per_run), flags.count(True))

    def test_refit_sigma_a_matches_the_service(self):
        # The same numbers (the export's are the stored doubles, written in round-trip form) through the same
        # formulas; only the order of the floating-point operations differs (the service solves the weighted
        # least squares by Eigen's QR, this by the 2x2 normal equations), so they agree to rounding: a relative
        # 1e-9 allows for that and for the small condition number of the 3-point design, while a snapshot
        # flipped from accepted to rejected or one stress column read wrong moves sigma_a by far more.
        rows = self.client.export(sweep=self.sweep["id"], **ANALYSIS)
        a, a_err, used = refit_sigma_a(rows)
        fit = self.client.fit(0.7, 0.05, 8, **ANALYSIS)
        self.assertNotIn("error", fit, fit.get("error"))
        self.assertEqual(used, fit["runs"]["used"])
        self.assertAlmostEqual(a, fit["sigma_a"], delta=1e-9 * max(1.0, abs(a)))
        self.assertAlmostEqual(a_err, fit["sigma_a_err"], delta=1e-9 * max(1.0, abs(a_err)))

    def test_refit_with_window_averages(self):
        # window=true: the filter and the means read the window averages (the export's window_stress_xy).
        options = dict(ANALYSIS, window=True)
        rows = self.client.export(sweep=self.sweep["id"], **options)
        a, _, used = refit_sigma_a(rows, "window_stress_xy")
        fit = self.client.fit(0.7, 0.05, 8, **options)
        if "error" in fit and fit["sigma_a"] is None:
            self.skipTest("the tiny sweep cannot be fitted on window averages: " + fit["error"])
        self.assertEqual(used, fit["runs"]["used"])
        self.assertAlmostEqual(a, fit["sigma_a"], delta=1e-9 * max(1.0, abs(a)))

    def test_refit_from_the_csv_and_its_metadata(self):
        # The CSV read with the csv module (pandas is optional), typed by the data dictionary's columns, refitted
        # under the options the metadata document records: the service's fit of the same selection.
        for options in (ANALYSIS, dict(ANALYSIS, window=True)):
            query = dict(sweep=self.sweep["id"], format="csv", **options)
            with self.client._open("GET", "/v1/export", query) as r:
                text = io.TextIOWrapper(r, encoding="utf-8", newline="").read()
            table = list(csv.reader(io.StringIO(text)))
            names = [c["name"] for c in self.client.export_columns()]
            self.assertEqual(table[0], names)
            meta = self.client.export_metadata(sweep=self.sweep["id"], **options)
            self.assertEqual(meta["columns"], self.client.export_columns())
            acceptance = meta["acceptance"]
            self.assertEqual(acceptance["threshold"], options["threshold"])
            rows = [{name: typed(name, v) for name, v in zip(table[0], line)} for line in table[1:]]
            self.assertTrue(all(isinstance(r["accepted"], bool) for r in rows))
            self.assertFalse(any(r["accepted"] and not r["judged"] for r in rows))
            stress = "window_stress_xy" if acceptance["window"] else "stress_xy"
            a, _, used = refit_sigma_a([r for r in rows if r["superseded_by"] is None], stress)
            fit = self.client.fit(0.7, 0.05, 8, sweep=self.sweep["id"], filter=acceptance["mode"],
                                  threshold=acceptance["threshold"], window=acceptance["window"], bootstrap=0)
            if fit["sigma_a"] is None:
                self.skipTest("the tiny sweep cannot be fitted: " + fit["error"])
            self.assertEqual(used, fit["runs"]["used"])
            self.assertAlmostEqual(a, fit["sigma_a"], delta=1e-9 * max(1.0, abs(a)))

    @unittest.skipIf(pandas is None, "pandas is not installed (Debian: python3-pandas)")
    def test_export_as_frame(self):
        rows = self.client.export(sweep=self.sweep["id"], **ANALYSIS)
        frame = self.client.export(sweep=self.sweep["id"], as_frame=True, **ANALYSIS)
        self.assertEqual(list(frame.columns), list(rows[0].keys()))
        self.assertEqual(len(frame), len(rows))
        self.assertEqual(list(frame["accepted"]), [r["accepted"] for r in rows])
        self.assertEqual(list(frame["stress_xy"]), [r["stress_xy"] for r in rows])  # bit-equal: round-trip text
        means = frame[frame["accepted"]].groupby("run_id")["stress_xy"].mean()
        self.assertEqual(len(means), refit_sigma_a(rows)[2])

    def test_api_errors(self):
        with self.assertRaises(wetgran.ApiError) as e:
            self.client.export(sweep=self.sweep["id"], per="bogus")
        self.assertEqual(e.exception.status, 422)
        self.assertEqual(e.exception.field, "per")
        self.assertIn("snapshot", e.exception.allowed)
        with self.assertRaises(wetgran.ApiError) as e:
            self.client.export(sweep="s999")
        self.assertEqual(e.exception.status, 404)
        self.assertEqual(e.exception.problem["field"], "sweep")
        with self.assertRaises(wetgran.ApiError) as e:
            self.client.submit(phi=2, eps=0.05, shear_rate=0.1)
        self.assertEqual((e.exception.status, e.exception.field), (422, "phi"))

    def test_extend(self):
        # At another eps than the grid: the fits of the grid's point see no extra runs.
        params = dict(phi=0.7, eps=0.1, shear_rate=0.1, L=8, strain=1.5, strain_skip=0.5, snapshots=6)
        parent = self.client.submit(**params)
        self.client.wait([parent["id"]], progress=False, timeout=60, poll=0.2)
        spacing = (params["strain"] - params["strain_skip"]) / (params["snapshots"] - 1)
        child = self.client.extend(parent["id"], strain=params["strain"] + 2 * spacing)
        self.assertEqual(child["parent"], parent["id"])
        self.assertEqual(child["params"]["snapshots"], params["snapshots"] + 2)
        (done,) = self.client.wait([child["id"]], progress=False, timeout=60, poll=0.2)
        self.assertEqual(done["state"], "done")
        self.assertEqual(self.client.result(child["id"])["provenance"]["continued_from"], parent["id"])
        again = self.client.extend(parent["id"], strain=params["strain"] + 2 * spacing)
        self.assertEqual((again["id"], again["reused"]), (child["id"], True))
        respaced = self.client.extend(parent["id"], strain=params["strain"] + 0.4 * spacing)  # off the grid
        self.assertEqual(respaced["params"]["snapshots"], params["snapshots"] + 1)
        self.assertIn("computed from the start", respaced["extension_note"])
        with self.assertRaises(wetgran.ApiError) as e:
            self.client.extend(parent["id"], strain=params["strain"])  # not longer
        self.assertEqual((e.exception.status, e.exception.field), (400, "strain"))

    def test_list_calls(self):
        # Pages of two of the sweep's done runs, followed by their cursors, give the sweep's runs once each.
        seen, cursor = [], None
        while True:
            page = self.client.runs(sweep=self.sweep["id"], state="done", limit=2, cursor=cursor)
            self.assertLessEqual(len(page["runs"]), 2)
            seen += [r["id"] for r in page["runs"]]
            cursor = page["next_cursor"]
            if cursor is None:
                break
        self.assertEqual(sorted(seen), sorted(r["id"] for r in self.done["runs"]))
        self.assertEqual(self.client.runs(sweep=self.sweep["id"], state="failed")["runs"], [])
        self.assertIn(self.sweep["id"], [s["id"] for s in self.client.sweeps()["sweeps"]])

    def test_cancel_and_retry_a_run(self):
        run = self.client.submit(phi=0.7, eps=0.05, shear_rate=0.1, L=8, strain=400, seed=97)
        self.assertEqual(self.client.cancel(run["id"])["state"], "cancelled")
        self.assertEqual(self.client.run(run["id"])["state"], "cancelled")
        with self.assertRaises(wetgran.ApiError) as e:
            self.client.cancel(run["id"])
        self.assertEqual((e.exception.status, e.exception.field), (409, "state"))
        self.assertIn(self.client.retry(run["id"])["state"], ("queued", "running"))
        with self.assertRaises(wetgran.ApiError) as e:
            self.client.retry(run["id"])
        self.assertEqual(e.exception.status, 409)
        self.assertEqual(self.client.cancel(run["id"])["state"], "cancelled")

    def test_cancel_and_retry_a_sweep(self):
        sweep = self.client.sweep(phi=0.7, eps=0.05, L=8, shear_rate=0.1, seeds=[95, 96], strain=400)
        cancelled = self.client.cancel_sweep(sweep["id"])
        self.assertEqual((cancelled["action"], cancelled["changed"]), ("cancel", 2))
        self.assertEqual(self.client.sweep_status(sweep["id"], runs=False)["counts"].get("cancelled"), 2)
        retried = self.client.retry_sweep(sweep["id"])
        self.assertEqual((retried["action"], retried["changed"]), ("retry", 2))
        self.assertEqual(sorted(retried["runs"]), sorted(cancelled["runs"]))
        self.assertEqual(self.client.cancel_sweep(sweep["id"])["changed"], 2)
        with self.assertRaises(wetgran.ApiError) as e:
            self.client.cancel_sweep("s999")
        self.assertEqual(e.exception.status, 404)

    def test_critical_forces_and_universality(self):
        # Two decreasing ramps (2 seeds each) of the cosine protocol at one point (docs/api.md's example).
        sweep = self.client.sweep(protocol="cosine", phi=0.7, eps=0.05, L=8, force_amplitude=0,
                                  force_start=[0.05, 0.04], ramp_time=50, time=50, time_skip=0, seeds=2)
        done = self.client.wait(sweep["id"], progress=False, timeout=120, poll=0.2)
        self.assertEqual(done["counts"].get("done"), 4)
        points = self.client.critical_forces(phi=0.7, eps=0.05, L=8)["points"]
        self.assertEqual(len(points), 1)
        point = points[0]
        self.assertEqual((point["phi"], point["eps"], point["L"]), (0.7, 0.05, 8))
        # Ramps only: F_c is the ramp reading, from the slowest ramp (force_start 0.04): its seeds that
        # arrested after flowing (summary.arrest.time > 0).
        self.assertEqual(point["reading"], "ramp")
        slowest = sorted(r["id"] for r in done["runs"] if r["params"]["force_start"] == 0.04
                         and (self.client.result(r["id"])["summary"]["arrest"]["time"] or 0) > 0)
        self.assertTrue(slowest)
        self.assertEqual(sorted(point["run_ids"]), slowest)
        self.assertEqual(len(point["ramps"]), 2)
        self.assertEqual(self.client.critical_forces(phi=0.5)["points"], [])
        universality = self.client.universality(L=8)
        self.assertEqual([p["L"] for p in universality["points"]], [8])
        self.assertIsNone(self.client.universality(L=99)["B"])

    def test_stress_sweep_and_flow(self):
        # Held stresses from rest at a point without shear runs: 0.02 arrests, 0.3 flows (2 seeds each).
        sweep = self.client.sweep(protocol="stress", phi=0.8, eps=0.05, L=10, stress=[0.02, 0.3], time=60,
                                  time_skip=20, snapshots=5, arrest_window=10, seeds=2)
        done = self.client.wait(sweep["id"], progress=False, timeout=120, poll=0.2)
        self.assertEqual(done["counts"].get("done"), 4)
        self.assertEqual({r["params"]["protocol"] for r in done["runs"]}, {"stress"})
        flow = self.client.stress_flow(phi=0.8, eps=0.05, L=10)
        self.assertEqual((flow["sigma_y"]["below"], flow["sigma_y"]["above"]), (0.02, 0.3))
        self.assertEqual(flow["sigma_y"]["hold"], 60)
        self.assertEqual((flow["sigma_a_stress"]["below"], flow["sigma_a_stress"]["above"]), (None, None))
        self.assertEqual(flow["sigma_a_stress"]["trajectories"], [])
        self.assertIsNone(flow["ratio"])
        self.assertIsNone(flow["shear_fit"])
        low, high = flow["from_rest"]
        arrested = {r["id"] for r in done["runs"] if r["params"]["stress"] == 0.02}
        self.assertEqual({a["id"] for a in low["arrested"]}, arrested)
        self.assertEqual(high["flowing"], 2)
        rates = [self.client.result(r["id"])["summary"]["shear_rate_mean"] for r in done["runs"]
                 if r["params"]["stress"] == 0.3]
        self.assertAlmostEqual(high["shear_rate"], sum(rates) / 2, places=15)
        self.assertEqual(self.client.stress_flow(phi=0.8, eps=0.05, L=10, sweep=sweep["id"]), flow)
        with self.assertRaises(wetgran.ApiError) as e:
            self.client.stress_flow(phi=0.8, eps=0.05, L=12)
        self.assertEqual((e.exception.status, e.exception.field), (404, "phi"))
        with self.assertRaises(wetgran.ApiError) as e:
            self.client.stress_flow(phi=2, eps=0.05, L=10)
        self.assertEqual((e.exception.status, e.exception.field), (422, "phi"))

    def test_wait_times_out(self):
        run = self.client.submit(phi=0.7, eps=0.05, shear_rate=0.1, L=8, strain=200, seed=99)
        with self.assertRaises(TimeoutError):
            self.client.wait(run["id"], progress=False, timeout=0.3, poll=0.1)
        self.client._json("DELETE", "/v1/runs/" + urllib.parse.quote(run["id"]))


if __name__ == "__main__":
    unittest.main()
