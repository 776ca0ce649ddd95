"""wetgran.Client's studies against a real wgserverd: a tiny study with a loose target created, waited for
to its end and read back; cancelling it once it has ended is refused; a bad target names its field."""

import unittest

import wetgran
from daemon import Daemon
from wetgran.client import STUDY_END_STATES

# Tiny runs (L 8, strain 1) at three rates, every snapshot accepted (threshold 1000), as
# tests/server/test_studies.cpp makes a study that ends quickly.
POINT = dict(phi=0.7, eps=0.05, L=8, strain=1, strain_skip=0.5, snapshots=5)
DESIGN = dict(shear_rates=[0.05, 0.1, 0.2], seeds_per_rate=3)
ANALYSIS = dict(threshold=1000)


class StudyTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.daemon = Daemon(workers=2)
        cls.client = wetgran.Client(cls.daemon.url)

    @classmethod
    def tearDownClass(cls):
        cls.daemon.stop()

    def test_study_runs_to_an_end_state(self):
        created = self.client.study(point=POINT, target={"sigma_a_abs_err": 10}, budget=1000, design=DESIGN,
                                    analysis=ANALYSIS)
        self.assertEqual(created["state"], "running")
        self.assertEqual(created["budget_cpu_seconds"], 1000)
        self.assertEqual(created["target"], {"kind": "sigma_a_abs_err", "value": 10})
        self.assertEqual(len(created["runs"]), 9)
        end = self.client.wait_study(created["id"], progress=False, timeout=180, poll=0.2)
        self.assertIn(end["state"], STUDY_END_STATES)
        self.assertNotEqual(end["state"], "cancelled")
        self.assertTrue(end["history"], "the error-against-CPU curve has points")
        self.assertEqual(end, self.client.study_status(created["id"]))
        listed = [s["id"] for s in self.client.studies()["studies"]]
        self.assertIn(created["id"], listed)
        # an ended study cannot be cancelled
        with self.assertRaises(wetgran.ApiError) as e:
            self.client.cancel_study(created["id"])
        self.assertEqual(e.exception.status, 409)

    def test_cancel_a_running_study(self):
        # a tight target at a large budget, cancelled at once (a point of its own: no runs shared with the others)
        created = self.client.study(point=dict(POINT, phi=0.71), target=1e-4, budget=1e6, design=DESIGN, analysis=ANALYSIS)
        self.assertEqual(created["target"], {"kind": "sigma_a_rel_err", "value": 1e-4})
        answer = self.client.cancel_study(created["id"])
        self.assertEqual(answer["action"], "cancel")
        self.assertEqual(self.client.study_status(created["id"])["state"], "cancelled")

    def test_bad_target_names_its_field(self):
        with self.assertRaises(wetgran.ApiError) as e:
            self.client.study(point=POINT, target={"sigma_a_rel_err": 0}, budget=100)
        self.assertEqual(e.exception.status, 422)
        self.assertEqual(e.exception.field, "target.sigma_a_rel_err")
        with self.assertRaises(wetgran.ApiError) as e:
            self.client.study_status("no-such-study")
        self.assertEqual(e.exception.status, 404)

    def test_wait_study_times_out(self):
        created = self.client.study(point=dict(POINT, phi=0.72), target=1e-4, budget=1e6, design=DESIGN, analysis=ANALYSIS)
        try:
            with self.assertRaises(TimeoutError):
                self.client.wait_study(created["id"], progress=False, timeout=0)
        finally:
            self.client.cancel_study(created["id"])


if __name__ == "__main__":
    unittest.main()
