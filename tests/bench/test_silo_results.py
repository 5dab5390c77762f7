"""The readers and windows the bench tables share (bench/silo_results.py), the agreement of the
tables in results/paper/README.md with the scripts said to print them, and of the paper decks with
the generator they say wrote them (cases/paper/make_decks.py)."""
import math
import os
import subprocess
import sys
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "bench"))
import silo_results  # noqa: E402


def samples_every_10_ms(t_end):
    """Sample times as a run writes them: a sum of time steps, so off the 10 ms grid by round-off."""
    out, t, k = [], 0.0, 0
    while t < t_end:
        for _ in range(500):  # 500 steps of 2e-5 s per sample
            t += 2e-5
        k += 1
        out.append({"time_s": t, "A_Pa": float(k)})
    return out


class Windows(unittest.TestCase):
    def test_rest_window_takes_the_ten_samples_of_the_last_tenth_of_a_second(self):
        samples = samples_every_10_ms(3.0)
        self.assertNotEqual(samples[99]["time_s"], 1.0)  # the round-off the tolerance is for
        # Opening at 1.0 s, on a sample: the samples ending at 0.91 ... 1.00 s cover (0.9, 1.0].
        s = {"open_time_s": 1.0, "discharge_time_s": 1.0}
        rest = silo_results.in_window(samples, silo_results.rest_window(s))
        self.assertEqual([r["A_Pa"] for r in rest], [float(k) for k in range(91, 101)])
        self.assertAlmostEqual(silo_results.window_mean(samples, "A_Pa", silo_results.rest_window(s)), 95.5)

    def test_middle_half_of_the_discharge(self):
        samples = samples_every_10_ms(3.0)
        s = {"open_time_s": 1.0, "discharge_time_s": 1.0}
        lo, hi = silo_results.discharge_middle_window(s)
        self.assertAlmostEqual(lo, 1.25)
        self.assertAlmostEqual(hi, 1.75)
        mid = silo_results.in_window(samples, (lo, hi))
        self.assertEqual((mid[0]["A_Pa"], mid[-1]["A_Pa"], len(mid)), (126.0, 175.0, 50))

    def test_empty_window_reads_nan(self):
        v = silo_results.window_mean(samples_every_10_ms(0.5), "A_Pa", (2.0, 3.0))
        self.assertNotEqual(v, v)


class RateAlongTheDischarge(unittest.TestCase):
    def test_a_linear_mass_profile_has_one_rate_in_every_share(self):
        times = [0.01 * k for k in range(1001)]
        masses = [0.7 * t for t in times]  # 0.7 kg/s for 10 s
        rates = silo_results.rate_by_discharged_share(times, masses)
        self.assertEqual(len(rates), 10)
        for w in rates:
            self.assertAlmostEqual(w, 0.7, places=9)

    def test_a_head_driven_discharge_falls_as_the_root_of_the_mass_left(self):
        # Torricelli: dm/dt = k sqrt(M - m), so the mass left is (sqrt(M) - k t / 2)^2 and the load cell
        # reads x kg at t(x) = 2 (sqrt(M) - sqrt(M - x)) / k: each share's mean rate in closed form.
        M, k = 7.0, 0.3
        t_empty = 2 * math.sqrt(M) / k
        times = [t_empty * j / 20000 for j in range(20001)]
        masses = [M - (math.sqrt(M) - k * t / 2) ** 2 for t in times]
        rates = silo_results.rate_by_discharged_share(times, masses, windows=5)

        def t_of(x):
            return 2 * (math.sqrt(M) - math.sqrt(M - x)) / k

        for j, w in enumerate(rates):
            a, b = M * j / 5, M * (j + 1) / 5
            self.assertAlmostEqual(w, (b - a) / (t_of(b) - t_of(a)), delta=1e-3 * w)
        self.assertGreater(rates[0] / rates[3], 1.5)  # the first share runs far faster than the fourth

    def test_the_steady_rate_of_the_first_seconds_is_the_early_slope(self):
        # 0.7 kg/s after a 1 s start at rest, for 10 s, then 0.35 kg/s: by 8 s the load cell has 4.9 kg
        # and 20-80 % of it (0.98-3.92 kg) lies on the 0.7 kg/s line; the whole discharge mixes both.
        # The sample times are summed as silo sums them, so the "8 s" sample reads a little under 8.
        times, t = [], 0.0
        for _ in range(2001):
            times.append(t)
            t += 0.01
        masses = [0.0 if t < 1 else 0.7 * (t - 1) if t <= 11 else 7.0 + 0.35 * (t - 11) for t in times]
        cut_t, cut_m, cut = silo_results.load_cell_until(times, masses, 8.0)
        self.assertTrue(cut)
        self.assertGreaterEqual(cut_t[-1], 8.0)  # the first sample at or after the limit, where silo stops
        self.assertLess(cut_t[-2], 8.0)
        self.assertAlmostEqual(silo_results.steady_rate(cut_t, cut_m), 0.7, places=9)
        whole = silo_results.steady_rate(times, masses)
        self.assertLess(whole, 0.69)
        self.assertGreater(whole, 0.36)
        self.assertEqual(silo_results.load_cell_until(times, masses, 30.0), (times, masses, False))
        self.assertEqual(silo_results.steady_rate(*silo_results.load_cell_until(times, masses, 0.5)[:2]), 0.0)

    def test_no_discharge_has_no_shares(self):
        self.assertEqual(silo_results.rate_by_discharged_share([0.0, 1.0], [0.0, 0.0]), [])


class Outcome(unittest.TestCase):
    base = {"jammed": False, "emptied": True, "remaining_count": 0, "remaining_mass_kg": 0.0, "charged_mass_kg": 7.0}

    def test_as_the_summary_says_it(self):
        self.assertEqual(silo_results.outcome(dict(self.base, stopped_with_residue=False)), "emptied")
        self.assertEqual(silo_results.outcome(dict(self.base, stopped_with_residue=True, jammed=True)), "residue")
        jam = dict(self.base, stopped_with_residue=False, jammed=True, emptied=False, remaining_mass_kg=6.7)
        self.assertEqual(silo_results.outcome(jam), "jammed")
        stop = dict(self.base, stopped_with_residue=False, emptied=False, remaining_count=10)
        self.assertEqual(silo_results.outcome(stop), "time-limit")

    def test_summaries_from_before_the_residue_rule(self):
        one_bean = dict(self.base, jammed=True, emptied=False, remaining_count=1, remaining_mass_kg=0.0003)
        self.assertEqual(silo_results.outcome(one_bean), "residue")
        arch = dict(one_bean, remaining_count=7359, remaining_mass_kg=6.69)
        self.assertEqual(silo_results.outcome(arch), "jammed")


def table_rows(text, first_column_pattern):
    return [line for line in text.splitlines() if line.startswith("| ") and first_column_pattern(line)]


class PaperTables(unittest.TestCase):
    """results/paper/README.md says its deck and sensor tables are these scripts' output."""

    def run_script(self, name):
        return subprocess.run([os.path.join(ROOT, "bench", name)], check=True, capture_output=True, text=True).stdout

    def readme(self):
        with open(os.path.join(ROOT, "results", "paper", "README.md")) as f:
            return f.read()

    def test_deck_table(self):
        printed = self.run_script("paper-deck-table")
        is_deck_row = lambda line: " kg) |" in line
        self.assertTrue(table_rows(printed, is_deck_row))
        self.assertEqual(table_rows(printed, is_deck_row), table_rows(self.readme(), is_deck_row))
        self.assertIn(printed.splitlines()[0], self.readme())  # "N of the twelve conditions have run."

    def test_sensor_table(self):
        printed = self.run_script("paper-sensor-table").splitlines()[2:]
        self.assertTrue(printed)
        readme = self.readme()
        start = readme.index("| deck | window | A | B | C | D | E |")
        table = []
        for line in readme[start:].splitlines()[2:]:  # the whole table, to its first other line
            if not line.startswith("|"):
                break
            table.append(line)
        self.assertEqual(printed, table)


class PaperDecks(unittest.TestCase):
    def test_the_committed_decks_are_what_make_decks_writes(self):
        sys.path.insert(0, os.path.join(ROOT, "cases", "paper"))
        import make_decks

        written = make_decks.decks()
        self.assertEqual(len(written), 13)
        for name, text in written.items():
            with open(os.path.join(ROOT, "cases", "paper", name)) as f:
                self.assertEqual(f.read(), text, f"cases/paper/{name} differs from make_decks.py's output")

    def test_the_validation_set_is_what_make_decks_writes_from_its_parameters(self):
        sys.path.insert(0, os.path.join(ROOT, "cases", "paper"))
        import make_decks

        written = make_decks.validation_decks()
        self.assertEqual(len(written), 36)  # twelve conditions: full, reduced and quick charges
        for name, text in written.items():
            with open(os.path.join(ROOT, "cases", "validation", name)) as f:
                self.assertEqual(f.read(), text, f"cases/validation/{name} differs from make_decks.py --validation")
        on_disk = {os.path.relpath(os.path.join(d, n), os.path.join(ROOT, "cases", "validation"))
                   for d, _, files in os.walk(os.path.join(ROOT, "cases", "validation")) for n in files
                   if n.endswith(".prm")}
        self.assertEqual(on_disk, set(written), "a deck in cases/validation that the generator does not write")

    def test_the_derived_densities_keep_the_dry_mass(self):
        sys.path.insert(0, os.path.join(ROOT, "cases", "paper"))
        import make_decks

        props = make_decks.properties()
        # The clump's union by inclusion-exclusion against a direct count on a fine grid.
        row = props[60]
        d = math.sqrt(float(row["width_mm"]) * float(row["thickness_mm"]))
        a = 0.5 * (float(row["length_mm"]) - d)
        n, inside = 120, 0
        lo, hi = -(a + d / 2), a + d / 2
        for i in range(n):
            x = lo + (hi - lo) * (i + 0.5) / n
            for j in range(n):
                y = -d / 2 + d * (j + 0.5) / n
                for k in range(n):
                    z = -d / 2 + d * (k + 0.5) / n
                    if any((x - c) ** 2 + y * y + z * z <= d * d / 4 for c in (-a, 0.0, a)):
                        inside += 1
        grid_mm3 = inside * (hi - lo) * d * d / n ** 3
        self.assertAlmostEqual(make_decks.bean_volume_m3(60, row) * 1e9 / grid_mm3, 1.0, delta=0.01)
        dry_12 = make_decks.DENSITY_KG_M3 * make_decks.bean_volume_m3(12, props[12]) * (1 - 0.12)
        for m in (12, 20, 40, 60):
            bean_kg = make_decks.derived_density_kg_m3(m, props) * make_decks.bean_volume_m3(m, props[m])
            self.assertAlmostEqual(bean_kg * (1 - m / 100) / dry_12, 1.0, places=12)

    def test_the_unmeasured_moistures_follow_step_4_of_the_procedure(self):
        # cases/validation/README.md, step 4: 20 % and 40 % have no measured outcomes; their
        # bean-on-bean friction is linear in moisture between the fitted 12 % and 60 % values
        # (a refit of either end must carry to them), their density is step 1's, and the rolling
        # friction is the one unfitted value of step 2 at every moisture.
        sys.path.insert(0, os.path.join(ROOT, "cases", "paper"))
        import make_decks

        cal, props = make_decks.validation_parameters(), make_decks.properties()
        self.assertEqual(sorted(cal), [12, 20, 40, 60])
        lo, hi = cal[12]["pp_friction"], cal[60]["pp_friction"]
        for m in (20, 40):
            expected = lo + (hi - lo) * (m - 12) / (60 - 12)
            self.assertAlmostEqual(cal[m]["pp_friction"], expected, delta=1e-5 * expected,  # (the file keeps six digits)
                                   msg=f"parameters.csv: the {m} % friction is not interpolated from 12 and 60 %")
        for m in (12, 20, 40, 60):
            self.assertAlmostEqual(cal[m]["density_kg_m3"] / make_decks.derived_density_kg_m3(m, props), 1.0,
                                   delta=1e-5, msg=f"parameters.csv: the {m} % density is not step 1's")
            self.assertEqual(cal[m]["pp_rolling_friction"], cal[12]["pp_rolling_friction"])

    def test_time_step_within_a_fifth_of_the_rayleigh_time(self):
        sys.path.insert(0, os.path.join(ROOT, "cases", "paper"))
        import make_decks

        # the 12 % bean at the reduced 5e7 Pa: 1.02e-4 s, as silo prints it for the 12 % decks
        self.assertAlmostEqual(make_decks.rayleigh_time_s(0.00394, 1200, 5e7, 0.138), 1.0175e-4, delta=2e-8)
        steps = {name: next(line.split("=")[1].strip() for line in text.splitlines() if "set Time step" in line)
                 for name, text in make_decks.decks().items()}
        self.assertEqual({v for k, v in steps.items() if k.startswith("soy40")}, {"4e-5"})
        self.assertEqual({v for k, v in steps.items() if not k.startswith("soy40")}, {"2e-5"})


if __name__ == "__main__":
    unittest.main()
