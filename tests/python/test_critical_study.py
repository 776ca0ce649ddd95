"""wetgran.Client's critical-force studies against a real wgserverd: a tiny study with a loose target created,
waited for to its end (met, with its bracket, F_c and survival curves) and read back; a bad design names
its field."""

import unittest

import wetgran
from daemon import Daemon

# Tiny cosine runs (L 8, holds of 40 tau) and a target the starting bracket [F, 3F] meets, as
# tests/server/test_critical_studies.cpp makes a study that is met.
POINT = dict(phi=0.8, eps=0.05, L=8, snapshots=5, arrest_window=20)
DESIGN = dict(seeds=2, ramp_force_start=0.2, ramp_time=100, hold_time=40, hold_ramp_time=20)


class CriticalStudyTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.daemon = Daemon(workers=2)
        cls.client = wetgran.Client(cls.daemon.url)

    @classmethod
    def tearDownClass(cls):
        cls.daemon.stop()

    def test_study_is_met_with_a_bracket(self):
        created = self.client.critical_force_study(point=POINT, budget=1000, target_width=1.0, design=DESIGN)
        self.assertEqual(created["kind"], "critical_force")
        self.assertEqual(created["state"], "running")
        self.assertEqual(len(created["runs"]), 1)  # the range ramp
        end = self.client.wait_study(created["id"], progress=False, timeout=120, poll=0.2)
        self.assertEqual(end["state"], "met", end["reason"])
        lo, hi = end["bracket"]["lo"], end["bracket"]["hi"]
        self.assertLess(lo, hi)
        self.assertAlmostEqual(end["F_c"], (lo + hi) / 2)
        self.assertGreaterEqual(end["F_c_err"], (hi - lo) / 2)
        self.assertGreaterEqual(end["converged_hold"], 80)
        held = {f["force"]: f for f in end["forces"]}
        self.assertIn(lo, held)
        self.assertIn(hi, held)
        self.assertEqual(end, self.client.study_status(created["id"]))

    def test_bad_design_names_its_field(self):
        with self.assertRaises(wetgran.ApiError) as e:
            self.client.critical_force_study(point=POINT, budget=1000, design=dict(DESIGN, hold_time=1))
        self.assertEqual(e.exception.status, 422)
        self.assertEqual(e.exception.field, "design.hold_time")
        with self.assertRaises(wetgran.ApiError) as e:
            self.client.critical_force_study(point=POINT, budget=1000, target_width=0)
        self.assertEqual(e.exception.field, "target.bracket_rel_width")


if __name__ == "__main__":
    unittest.main()
