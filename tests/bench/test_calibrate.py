"""bench/calibrate, the validation procedure's friction fit (cases/validation/README.md step 3), on
made-up grid points whose flow rate is linear in the friction, so that the fit has a closed form:
with W_sim(mu, D) = W0(D) (1 - 2 mu) and the measured W(D) = W0(D) (1 - 2 mu*), the objective
sum_D ln(W_sim / W_meas)^2 is zero at mu* alone, and the fit must find it between the grid points.
The grid points are written as `silo validate` folders (runs/<condition>/seed<k>/ with a manifest
and a summary), as bench/validation-campaign leaves them, and as a friction-scan table."""
import copy
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CALIBRATE = os.path.join(ROOT, "bench", "calibrate")
W0 = {40: 0.5, 50: 0.9, 60: 1.5}  # kg/s at friction 0
MU_STAR = 0.13

DECK = {"Bean": {"Moisture content": "12", "Density": "1200"},
        "Geometry": {"Orifice diameter": "0.040", "Hopper angle": "55"},
        "Particle-particle": {"Friction": "0", "Restitution": "0.434"},
        "Procedure": {"Jam time": "2"}}


def rate(mu, d):
    return W0[d] * (1 - 2 * mu)


def write_measured(folder, jam_40=False):
    path = os.path.join(folder, "measured.csv")
    with open(path, "w") as f:
        f.write("# made up: the rates of the closed form at the friction MU_STAR\n")
        f.write("moisture_pct,orifice_mm,jammed,flow_rate_kg_s\n")
        for d in W0:
            jammed = jam_40 and d == 40
            f.write(f"12,{d},{'yes' if jammed else 'no'},{'' if jammed else rate(MU_STAR, d)}\n")
    return path


def write_campaign(folder, mu, jammed=(), unfinished=(), seeds=(1,), change=None, moisture="12", seeds_for=None,
                   manifest=True, extra_seed=False):
    """One grid point as a silo validate folder: every orifice, the given seeds (seeds_for: another
    list for some orifices), a validate manifest saying so (or, manifest=False, a campaign record's
    campaign.log); extra_seed: a seed folder beyond them, of another friction, as an earlier
    validate in the folder leaves it."""
    os.makedirs(os.path.join(folder, "runs"))
    if manifest:
        with open(os.path.join(folder, "manifest.json"), "w") as f:
            json.dump({"seeds": len(seeds), "seeds_for": {f"soy12_d{d}": len(v) for d, v in (seeds_for or {}).items()}}, f)
    else:
        with open(os.path.join(folder, "campaign.log"), "w") as f:
            f.write("# 2026-12-21T12:00:00Z sitting of at most 1 h\n# /cache/bin/silo validate --cases c --seeds "
                    f"{len(seeds)} --jobs 2 --out o --resume"
                    + ("" if not seeds_for else " --seeds-for " + ",".join(f"soy12_d{d}={len(v)}" for d, v in seeds_for.items()))
                    + "\nsilo validate: 3 conditions\n")
    for d in W0:
        runs = list((seeds_for or {}).get(d, seeds)) + ([len(seeds) + 5] if extra_seed else [])
        for seed in runs:
            run = os.path.join(folder, "runs", f"soy12_d{d}", f"seed{seed}")
            os.makedirs(os.path.join(run, "dem"))
            deck = copy.deepcopy(DECK)
            deck["Particle-particle"]["Friction"] = f"{mu:g}"
            deck["Geometry"]["Orifice diameter"] = f"{d / 1000:.3f}"
            deck["Bean"]["Moisture content"] = moisture
            deck["Run"] = {"Seed": str(seed), "Threads": "1"}  # (as silo dem --seed writes it: not the physics)
            if seed > len(seeds) + 4:
                deck["Particle-particle"]["Friction"] = "0.7"
            if change:
                section, entry, value = change
                deck[section][entry] = value
            with open(os.path.join(run, "manifest.json"), "w") as f:
                json.dump({"parameters": deck, "seed": seed}, f)
            if (d, seed) in unfinished:
                continue  # a run at its checkpoint: no summary yet
            if seed > len(seeds) + 4:
                continue
            jam = (d, seed) in jammed
            s = {"flow_rate_kg_s": 0.0 if jam else rate(mu, d) * (1 + 0.01 * (seed - 1)), "jammed": jam,
                 "emptied": not jam, "remaining_count": 100 if jam else 0, "remaining_mass_kg": 1.0 if jam else 0.0,
                 "charged_mass_kg": 7.0, "stopped_with_residue": False}
            with open(os.path.join(run, "dem", "summary.json"), "w") as f:
                json.dump(s, f)
    return folder


def write_load_cells(folder, end_s, limit_s=None, stops=None, jam_after=None):
    """Give every flowing run of a grid point a load cell (dem/mass.csv, 0.01 s samples summed as
    silo sums them): its summary's rate W for the first 10 s after the gate opened, W / 2 after
    that, to end_s (or stops[d] for orifice d). The summary's rate becomes that of the whole
    profile, and a run ending at its deck's time limit (limit_s, or the stop) says so (time-limit,
    not emptied). jam_after {(d, seed): t}: that run flows at W until t, then no bean leaves, and
    it ends jammed 2 s later (the decks' Jam time)."""
    for condition in os.listdir(os.path.join(folder, "runs")):
        d = int(condition.split("_d")[1])
        for seed_dir in os.listdir(os.path.join(folder, "runs", condition)):
            run = os.path.join(folder, "runs", condition, seed_dir)
            summary_path = os.path.join(run, "dem", "summary.json")
            if not os.path.isfile(summary_path):
                continue
            with open(summary_path) as f:
                s = json.load(f)
            jam_at = (jam_after or {}).get((d, int(seed_dir[4:])))
            if s["jammed"] and jam_at is None:
                continue
            with open(os.path.join(run, "manifest.json")) as f:
                friction = float(json.load(f)["parameters"]["Particle-particle"]["Friction"])
            w = rate(friction, d) if jam_at is not None else s["flow_rate_kg_s"]
            end = jam_at + 2 if jam_at is not None else (stops or {}).get(d, end_s)
            times, t = [], 0.0
            while True:  # to the first sample at or after the end, where silo stops
                times.append(t)
                if t >= end:
                    break
                t += 0.01
            masses = [w * min(t, jam_at) if jam_at is not None else w * t if t <= 10 else w * 10 + 0.5 * w * (t - 10)
                      for t in times]
            with open(os.path.join(run, "dem", "mass.csv"), "w") as f:
                f.write("# Load cell\n# against time since the gate opened\ntime_s,discharged_kg\n")
                f.writelines(f"{t!r},{m!r}\n" for t, m in zip(times, masses))
            lo, hi = 0.2 * masses[-1], 0.8 * masses[-1]
            pts = [(t, m) for t, m in zip(times, masses) if lo <= m <= hi]
            n, st, sm = len(pts), sum(t for t, _ in pts), sum(m for _, m in pts)
            stt, stm = sum(t * t for t, _ in pts), sum(t * m for t, m in pts)
            s["flow_rate_kg_s"] = (n * stm - st * sm) / (n * stt - st * st)
            if jam_at is not None:
                s["flow_rate_kg_s"] = 0.0
            elif limit_s is not None or stops:
                s["emptied"], s["remaining_count"] = False, 100
            with open(summary_path, "w") as f:
                json.dump(s, f)
            if limit_s is not None or stops:
                manifest = os.path.join(run, "manifest.json")
                with open(manifest) as f:
                    m = json.load(f)
                m["parameters"]["Procedure"]["Maximum discharge time"] = f"{end:g}"
                with open(manifest, "w") as f:
                    json.dump(m, f)
    return folder

def calibrate(*args):
    p = subprocess.run([sys.executable, CALIBRATE, "--moisture", "12", *args], capture_output=True, text=True)
    fit = [json.loads(line[5:]) for line in p.stdout.splitlines() if line.startswith("fit: ")]
    return p.returncode, fit[0] if fit else None, p.stdout + p.stderr


class FitOnCampaigns(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name

    def tearDown(self):
        self.tmp.cleanup()

    def point(self, mu, **kw):
        return write_campaign(os.path.join(self.dir, f"mu{mu:g}"), mu, **kw)

    def test_the_fit_finds_the_friction_of_the_closed_form_between_grid_points(self):
        measured = write_measured(self.dir)
        rc, fit, out = calibrate("--measured", measured, *(self.point(mu) for mu in (0.0, 0.1, 0.2)))
        self.assertEqual(rc, 0, out)
        self.assertAlmostEqual(fit["friction"], MU_STAR, delta=0.0011, msg=out)  # the search's 1/100 of a segment
        self.assertLess(fit["objective"], 1e-4)
        self.assertFalse(fit["on_edge"])
        for d in ("40", "50", "60"):
            self.assertAlmostEqual(fit["ratio_to_measured"][d], 1.0, delta=0.01)

    def test_the_floor_of_beverloos_form_is_zero_for_rates_of_that_form(self):
        # Measured rates exactly W = C (D - 6 mm)^2.5: the best curve of the form meets them (S = 0)
        # at x = 6 mm; the closed form's rates (W0, not of the form) leave a floor above 0.
        path = os.path.join(self.dir, "beverloo.csv")
        with open(path, "w") as f:
            f.write("moisture_pct,orifice_mm,jammed,flow_rate_kg_s\n")
            for d in W0:
                f.write(f"12,{d},no,{2e-4 * (d - 6) ** 2.5}\n")
        points = [self.point(mu) for mu in (0.0, 0.1, 0.2)]
        rc, fit, out = calibrate("--measured", path, *points)
        self.assertEqual(rc, 0, out)
        self.assertAlmostEqual(fit["beverloo_floor"]["empty_annulus_mm"], 6.0, delta=0.011, msg=out)
        self.assertLess(fit["beverloo_floor"]["objective"], 1e-7)
        rc, fit, out = calibrate("--measured", write_measured(self.dir), *points)
        self.assertGreater(fit["beverloo_floor"]["objective"], 1e-4, out)
        # (the made-up model is not of the form either, so it can go under the floor, which binds
        # models of the form only)
        self.assertLess(fit["objective"], fit["beverloo_floor"]["objective"], out)

    def test_a_measured_jam_rules_out_the_frictions_that_flow(self):
        # The study saw 40 mm jam; the model jams it (both seeds) from friction 0.2 on. The rates of
        # 50 and 60 mm point at 0.13, but only 0.2 and above are admissible: the fit is 0.2, on the edge.
        measured = write_measured(self.dir, jam_40=True)
        points = [self.point(0.1, seeds=(1, 2)),
                  self.point(0.2, seeds=(1, 2), jammed={(40, 1), (40, 2)}),
                  self.point(0.3, seeds=(1, 2), jammed={(40, 1), (40, 2)})]
        rc, fit, out = calibrate("--measured", measured, *points)
        self.assertEqual(rc, 0, out)
        self.assertEqual(fit["admissible"], [0.2, 0.3])
        self.assertAlmostEqual(fit["friction"], 0.2, delta=1e-9)
        self.assertTrue(fit["on_edge"])
        self.assertIn("the friction below it: the measured jams rule it out (0.1 flows where the study saw a jam)", out)

    def test_where_no_friction_jams_the_fit_is_the_rates_alone_bounded_from_below(self):
        # The study saw 40 mm jam; the model flows there at every friction. The rates alone point at
        # MU_STAR, between 0.1 and 0.2; bounded from below at 0.15 (a drier moisture's fit), the fit
        # is the bound, on the edge; a measured flow that jams still rules its point out.
        measured = write_measured(self.dir, jam_40=True)
        points = [self.point(mu) for mu in (0.0, 0.1, 0.2)]
        rc, fit, out = calibrate("--measured", measured, *points)
        self.assertEqual(rc, 0, out)
        self.assertFalse(fit["jams_reproduced"])
        self.assertAlmostEqual(fit["friction"], MU_STAR, delta=0.0011, msg=out)
        self.assertFalse(fit["on_edge"], out)
        rc, fit, out = calibrate("--at-least", "0.15", "--measured", measured, *points)
        self.assertEqual(rc, 0, out)
        self.assertAlmostEqual(fit["friction"], 0.15, delta=1e-9, msg=out)
        self.assertTrue(fit["on_edge"], out)
        self.assertIn("the lower bound --at-least", out)
        rc, fit, out = calibrate("--at-least", "0.15", "--measured", measured, points[0], points[1],
                                 write_campaign(os.path.join(self.dir, "jam50"), 0.2, jammed={(50, 1)}))
        self.assertNotEqual(rc, 0, out)
        self.assertIsNone(fit["friction"], out)
        self.assertIn("no admissible friction on the grid [0.0, 0.1, 0.2] from 0.15 up: the measured flows are not reproduced", out)
        # where a friction of the grid jams 40 mm, the jam holds the fit as before (0.2, not the rates' 0.13)
        rc, fit, out = calibrate("--measured", measured, points[0], points[1],
                                 write_campaign(os.path.join(self.dir, "jam40"), 0.2, jammed={(40, 1)}))
        self.assertTrue(fit["jams_reproduced"], out)
        self.assertAlmostEqual(fit["friction"], 0.2, delta=1e-9, msg=out)

    def test_a_bound_inside_a_segment_below_the_fit_leaves_it_off_the_edge(self):
        measured = write_measured(self.dir)
        rc, fit, out = calibrate("--at-least", "0.11", "--measured", measured, *(self.point(mu) for mu in (0.0, 0.1, 0.2)))
        self.assertEqual(rc, 0, out)
        self.assertAlmostEqual(fit["friction"], MU_STAR, delta=0.0011, msg=out)
        self.assertFalse(fit["on_edge"], out)

    def test_a_friction_that_jams_where_the_study_saw_a_jam_keeps_the_jam_in_the_fit(self):
        # 0.2 jams 40 mm as the study saw, but 50 mm too: no point is admissible, and the fit to the
        # rates alone is not the answer, since the model can jam 40 mm.
        measured = write_measured(self.dir, jam_40=True)
        rc, fit, out = calibrate("--measured", measured, self.point(0.0), self.point(0.1),
                                 self.point(0.2, jammed={(40, 1), (50, 1)}))
        self.assertNotEqual(rc, 0, out)
        self.assertIsNone(fit["friction"], out)
        self.assertTrue(fit["jams_reproduced"], out)
        self.assertIn("the measured jams and flows are not reproduced", out)

    def test_a_point_taken_for_its_jam_alone_does_not_enter_the_fit_to_the_rates_unless_partial(self):
        # 0.2: 40 mm flowed (ruled out, taken as it is), but only 1 of the 3 seeds planned at 50 mm has
        # finished: its rates enter the fit to the rates alone only with --partial.
        measured = write_measured(self.dir, jam_40=True)
        c = self.point(0.2, seeds_for={50: (1,)})
        with open(os.path.join(c, "manifest.json"), "w") as f:
            json.dump({"seeds": 1, "seeds_for": {"soy12_d50": 3}}, f)
        points = (self.point(0.0), self.point(0.1), c)
        rc, fit, out = calibrate("--measured", measured, *points)
        self.assertEqual(rc, 0, out)
        self.assertAlmostEqual(fit["friction"], 0.1, delta=1e-9, msg=out)
        self.assertTrue(fit["on_edge"], out)
        self.assertIn("friction 0.2 has seeds not finished: left out of the fit to the rates alone", out)
        self.assertIn("the friction above it: 0.2 has seeds not finished", out)
        rc, fit, out = calibrate("--partial", "--measured", measured, *points)
        self.assertAlmostEqual(fit["friction"], MU_STAR, delta=0.0011, msg=out)

    def test_a_jam_in_one_seed_of_two_decides_for_the_jam(self):
        measured = write_measured(self.dir, jam_40=True)
        rc, fit, out = calibrate("--measured", measured, self.point(0.1, seeds=(1, 2), jammed={(40, 2)}))
        self.assertEqual(fit["admissible"], [0.1], out)
        self.assertIn(f"{rate(0.1, 40):.3f} (nan, 2, 1)", out)  # the flowing seed's rate, 2 seeds, 1 jammed

    def test_a_campaign_and_a_friction_scan_table_make_one_grid(self):
        measured = write_measured(self.dir)
        scan = os.path.join(self.dir, "scan.csv")
        with open(scan, "w") as f:
            f.write("# bench/friction-scan\nrun,Particle-particle/Friction,Geometry/Orifice diameter,seed,"
                    "flow_rate_kg_s,jammed,outcome\n")
            for d in W0:
                f.write(f"r{d},0.2,{d / 1000:.3f},1,{rate(0.2, d)},no,emptied\n")
        rc, fit, out = calibrate("--measured", measured, self.point(0.1), scan)
        self.assertEqual(rc, 0, out)
        self.assertEqual(fit["grid"], [0.1, 0.2])
        self.assertAlmostEqual(fit["friction"], MU_STAR, delta=0.0011)

    def test_an_unfinished_run_refuses_its_grid_point_and_partial_cannot_do_without_an_orifice(self):
        measured = write_measured(self.dir)
        points = (self.point(0.0), self.point(0.1, unfinished={(60, 1)}))
        rc, fit, out = calibrate("--measured", measured, *points)
        self.assertNotEqual(rc, 0)
        self.assertIn("not finished: soy12_d60 seed 1;", out)
        rc, fit, out = calibrate("--partial", "--measured", measured, *points)
        self.assertNotEqual(rc, 0)
        self.assertIn("soy12_d60 seed 1 has not finished; left out", out)
        self.assertIn("no run at (friction, orifice mm) [(0.1, 60)]", out)

    def test_grid_points_of_different_decks_are_refused(self):
        measured = write_measured(self.dir)
        rc, fit, out = calibrate("--measured", measured, self.point(0.0),
                                 self.point(0.1, change=("Procedure", "Jam time", "1")))
        self.assertNotEqual(rc, 0)
        self.assertIn("in more than the friction and the orifice: Procedure/Jam time", out)
        self.assertIsNone(fit)

    def test_a_campaign_of_another_moisture_is_refused(self):
        measured = write_measured(self.dir)
        rc, fit, out = calibrate("--measured", measured, self.point(0.0, moisture="60"))
        self.assertNotEqual(rc, 0)
        self.assertIn("is a 60 % deck, not 12 %", out)

    def test_a_validation_campaigns_folder_is_read_for_its_conditions_of_the_moisture(self):
        # The validation campaign runs every moisture in one folder: its 12 % conditions are a grid
        # point of the 12 % fit, and the others (here 60 %, one of them unfinished and another
        # jammed) are not read, whatever they hold.
        measured = write_measured(self.dir)
        pure = self.point(0.1)
        mixed = write_campaign(os.path.join(self.dir, "validation"), 0.1)
        for d in W0:
            src = os.path.join(mixed, "runs", f"soy12_d{d}")
            dst = os.path.join(mixed, "runs", f"soy60_d{d}")
            shutil.copytree(src, dst)
            with open(os.path.join(dst, "seed1", "manifest.json")) as f:
                m = json.load(f)
            m["parameters"]["Bean"]["Moisture content"] = "60"
            m["parameters"]["Particle-particle"]["Friction"] = "0.3"
            with open(os.path.join(dst, "seed1", "manifest.json"), "w") as f:
                json.dump(m, f)
        os.remove(os.path.join(mixed, "runs", "soy60_d50", "seed1", "dem", "summary.json"))
        with open(os.path.join(mixed, "runs", "soy60_d40", "seed1", "dem", "summary.json"), "w") as f:
            json.dump({"flow_rate_kg_s": 0.0, "jammed": True, "emptied": False, "remaining_count": 100,
                       "remaining_mass_kg": 1.0, "charged_mass_kg": 7.0, "stopped_with_residue": False}, f)
        low = self.point(0.0)
        rc, fit_pure, out = calibrate("--measured", measured, low, pure)
        self.assertEqual(rc, 0, out)
        rc, fit_mixed, out = calibrate("--measured", measured, low, mixed)
        self.assertEqual(rc, 0, out)
        self.assertIn("the conditions of other moistures (soy60_d40, soy60_d50, soy60_d60) are not read", out)
        self.assertEqual(fit_mixed["friction"], fit_pure["friction"])
        # A folder of none of the moisture's conditions is refused, by name.
        only_60 = os.path.join(self.dir, "only60")
        shutil.copytree(mixed, only_60)
        for d in W0:
            shutil.rmtree(os.path.join(only_60, "runs", f"soy12_d{d}"))
        rc, fit, out = calibrate("--measured", measured, low, only_60)
        self.assertNotEqual(rc, 0)
        self.assertIn("has no condition of 12 % (soy12_d<orifice mm>)", out)

    def test_more_seeds_where_the_jam_decides_and_a_record_that_keeps_only_its_log(self):
        # --seeds 1 --seeds-for soy12_d40=3, the 60 % grid point's layout, once as a validate folder
        # and once as a campaign's record (no manifest: the seeds come from its campaign.log).
        measured = write_measured(self.dir, jam_40=True)
        a = self.point(0.2, seeds_for={40: (1, 2, 3)}, jammed={(40, 1), (40, 3)})
        b = write_campaign(os.path.join(self.dir, "record"), 0.3, seeds_for={40: (1, 2, 3)},
                           jammed={(40, 1), (40, 2), (40, 3)}, manifest=False)
        rc, fit, out = calibrate("--measured", measured, a, b)
        self.assertEqual(rc, 0, out)
        self.assertIn("(nan, 3, 2)", out)  # 40 mm at 0.2: three seeds, two jammed (one rate, no sd)
        self.assertIn("jammed (3, 3)", out)  # 0.3: from the record
        self.assertEqual(fit["admissible"], [0.2, 0.3])

    def test_a_seed_not_started_refuses_the_grid_point_unless_partial(self):
        # One of the two finished 40 mm seeds jammed: the third (not started) decides the jam share.
        measured = write_measured(self.dir, jam_40=True)
        a = self.point(0.2, seeds_for={40: (1, 2)}, jammed={(40, 1)})  # the manifest below says three at 40 mm
        with open(os.path.join(a, "manifest.json"), "w") as f:
            json.dump({"seeds": 1, "seeds_for": {"soy12_d40": 3}}, f)
        rc, fit, out = calibrate("--measured", measured, a)
        self.assertNotEqual(rc, 0)
        self.assertIsNone(fit, out)
        self.assertIn("not finished: soy12_d40 seed 3 (not started, or running); a grid point is fitted", out)
        rc, fit, out = calibrate("--partial", "--measured", measured, a)
        self.assertIn("soy12_d40 seed 3 (not started, or running) has not finished; left out", out)
        self.assertIn(f"{rate(0.2, 40) * 1.01:.3f} (nan, 2, 1)", out)  # 40 mm on the two finished seeds
        self.assertEqual(fit["admissible"], [0.2], out)  # one jam in two: half

    def test_a_point_its_finished_runs_rule_out_is_taken_without_its_other_seeds_and_orifices(self):
        # The probe of bench/validation-campaign --conditions: at 0.1 only 40 mm has run, and two of
        # the three seeds planned there flowed where the study saw a jam; the third cannot make it
        # half. The point is out, with no --partial and no 50 or 60 mm; 0.2 and 0.3 are whole.
        measured = write_measured(self.dir, jam_40=True)
        probe = self.point(0.1, seeds_for={40: (1, 2)})
        for d in (50, 60):
            shutil.rmtree(os.path.join(probe, "runs", f"soy12_d{d}"))
        with open(os.path.join(probe, "manifest.json"), "w") as f:
            json.dump({"seeds": 1, "seeds_for": {"soy12_d40": 3}}, f)
        points = [probe, self.point(0.2, seeds=(1, 2), jammed={(40, 1), (40, 2)}),
                  self.point(0.3, seeds=(1, 2), jammed={(40, 1), (40, 2)})]
        rc, fit, out = calibrate("--measured", measured, *points)
        self.assertEqual(rc, 0, out)
        self.assertIn("taken as it is: its finished runs at 40 mm already rule friction 0.1 out", out)
        self.assertIn(f"| 0.1 | {rate(0.1, 40) * 1.005:.3f} (0.003, 2, 0) | not run | not run | nan | no |", out)
        self.assertEqual(fit["grid"], [0.1, 0.2, 0.3])
        self.assertEqual(fit["admissible"], [0.2, 0.3])
        self.assertAlmostEqual(fit["friction"], 0.2, delta=1e-9)
        self.assertIn("the friction below it: the measured jams rule it out (0.1 flows where the study saw a jam)", out)
        # A probe whose one finished seed flowed does not decide (two jams in three would still be
        # more than half): it is refused for its missing seeds, and with --partial for its orifices.
        os.remove(os.path.join(probe, "runs", "soy12_d40", "seed2", "dem", "summary.json"))
        rc, fit, out = calibrate("--measured", measured, *points)
        self.assertNotEqual(rc, 0)
        self.assertIn("not finished: soy12_d40 seed 2, soy12_d40 seed 3 (not started, or running)", out)
        rc, fit, out = calibrate("--partial", "--measured", measured, *points)
        self.assertNotEqual(rc, 0)
        self.assertIn("no run at (friction, orifice mm) [(0.1, 50), (0.1, 60)]", out)

    def test_a_seed_folder_beyond_the_campaigns_seeds_is_not_read(self):
        measured = write_measured(self.dir)
        rc, fit, out = calibrate("--measured", measured, self.point(0.1, extra_seed=True), self.point(0.2))
        self.assertEqual(rc, 0, out)
        self.assertIn("soy12_d40 seed 6 is not of the campaign's seeds; not read", out)
        self.assertAlmostEqual(fit["friction"], MU_STAR, delta=0.0011)

    def test_a_folder_of_two_frictions_is_refused(self):
        measured = write_measured(self.dir)
        a = self.point(0.1)
        with open(os.path.join(a, "runs", "soy12_d60", "seed1", "manifest.json")) as f:
            m = json.load(f)
        m["parameters"]["Particle-particle"]["Friction"] = "0.2"
        with open(os.path.join(a, "runs", "soy12_d60", "seed1", "manifest.json"), "w") as f:
            json.dump(m, f)
        rc, fit, out = calibrate("--measured", measured, a)
        self.assertNotEqual(rc, 0)
        self.assertIn("holds runs of more than one friction ([0.1, 0.2])", out)

    def test_until_fits_the_rates_of_the_first_seconds_and_matches_the_whole_discharge_beyond_its_end(self):
        # Rates of the closed form for 10 s, half of them after: the whole discharge's slope does not
        # find MU_STAR; --until 10 reads the first 10 s and does; --until past the end gives the
        # summaries' own rates (the same slope as silo's).
        measured = write_measured(self.dir)
        points = [write_load_cells(self.point(mu), end_s=30) for mu in (0.0, 0.1, 0.2)]
        rc, whole, out = calibrate("--measured", measured, *points)
        self.assertEqual(rc, 0, out)
        self.assertGreater(abs(whole["friction"] - MU_STAR), 0.02, out)
        rc, fit, out = calibrate("--until", "10", "--measured", measured, *points)
        self.assertEqual(rc, 0, out)
        self.assertAlmostEqual(fit["friction"], MU_STAR, delta=0.0011, msg=out)
        rc, beyond, out = calibrate("--until", "100", "--measured", measured, *points)
        self.assertAlmostEqual(beyond["friction"], whole["friction"], delta=1e-9, msg=out)

    def test_until_lets_the_time_limits_differ_and_refuses_a_run_stopped_before_it(self):
        measured = write_measured(self.dir, jam_40=True)
        # 40 mm: two seeds jam within the first 10 s, one flows; runs stopped at 10 s and at 12 s
        points = [write_load_cells(self.point(mu, seeds_for={40: (1, 2, 3)}, jammed={(40, 1), (40, 2)}), end_s=12,
                                   stops={40: 10}, jam_after={(40, 1): 3.0, (40, 2): 7.5}) for mu in (0.0, 0.1, 0.2)]
        rc, fit, out = calibrate("--measured", measured, *points)
        self.assertNotEqual(rc, 0)
        self.assertIn("in more than the friction and the orifice: Procedure/Maximum discharge time", out)
        rc, fit, out = calibrate("--until", "10", "--measured", measured, *points)
        self.assertEqual(rc, 0, out)
        self.assertEqual(fit["admissible"], [0.0, 0.1, 0.2], out)
        self.assertAlmostEqual(fit["friction"], MU_STAR, delta=0.0011, msg=out)
        # at 9 s, seed 2's jam (its last bean at 7.5 s, 2 s of none to 9.5 s) is not seen yet: 1 jam of 3
        rc, fit, out = calibrate("--until", "9", "--measured", measured, *points)
        self.assertIn("soy12_d40 seed 2 jammed after 9 s: under --until it has flowed", out)
        # (no friction of the grid jams 40 mm then: the fit is the rates' alone, and says so)
        self.assertFalse(fit["jams_reproduced"], out)
        self.assertEqual(fit["admissible"], [], out)
        self.assertIn("no friction on the grid [0.0, 0.1, 0.2] jams 40 mm in half its seeds as the study saw", out)
        self.assertAlmostEqual(fit["friction"], MU_STAR, delta=0.0011, msg=out)
        short = write_load_cells(self.point(0.3, seeds_for={40: (1, 2, 3)}, jammed={(40, 1), (40, 2)}), end_s=12,
                                 stops={40: 8}, jam_after={(40, 1): 3.0, (40, 2): 4.0})
        rc, fit, out = calibrate("--until", "10", "--measured", measured, *points, short)
        self.assertNotEqual(rc, 0)
        self.assertIn("soy12_d40 seed 3 was stopped by its time limit before --until 10 s", out)
        scan = os.path.join(self.dir, "scan.csv")
        with open(scan, "w") as f:
            f.write("run,Particle-particle/Friction,Geometry/Orifice diameter,seed,flow_rate_kg_s,jammed,outcome\n")
        rc, fit, out = calibrate("--until", "10", "--measured", measured, scan)
        self.assertNotEqual(rc, 0)
        self.assertIn("a friction-scan table does not have", out)

    def test_a_folder_without_runs_is_refused(self):
        rc, fit, out = calibrate("--measured", write_measured(self.dir), self.dir)
        self.assertNotEqual(rc, 0)
        self.assertIn("no runs/ folder", out)


if __name__ == "__main__":
    unittest.main()
