"""bench/wall-pressure-profile on a made-up run: rings of wall elements on the exact meridian of the
default silo (60 mm orifice), 22.5 deg apart, of areas that grow towards theta = 0, loaded by a
pressure linear in arc length and larger towards theta = 0, p(s, theta) = (100 + 2000 s)(1 + cos(theta)
/ 2) Pa, over the whole windows of the discharge's middle half (19 of the 0.1 s windows, which start
off the half's ends), and by a far larger one in the windows that reach outside it. Every ring
mean, the recorded sensor patch and each --patch must read the area-weighted mean of p over its
elements, as the test finds them from the elements' own arc, radius and angle."""
import json
import math
import os
import subprocess
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(ROOT, "bench", "wall-pressure-profile")

RADIUS, ORIFICE_RADIUS, ANGLE = 0.075, 0.030, math.radians(55.0)
Z_T = (RADIUS - ORIFICE_RADIUS) * math.tan(ANGLE)
SLANT = Z_T / math.sin(ANGLE)
BAND = 0.01
# 22.5 deg apart: 19 mm of arc or less from theta = 0 below r = 0.0484 m (the cone's lowest rings),
# more above, so that a patch's width at the local radius, not the barrel's, decides.
ANGLES = [22.5 * j for j in range(16)]
PATCH_HALF = 0.019


def area(theta_deg):
    """Larger towards theta = 0: an unweighted mean of the cosine field reads low."""
    return 1e-4 * (1.0 + 0.5 * math.cos(math.radians(theta_deg)))


def pressure_at(s, theta_deg):
    return (100.0 + 2000.0 * s) * (1.0 + 0.5 * math.cos(math.radians(theta_deg)))


def ring_arcs():
    """One ring at the middle of each band, counted from the transition: 7 bands down, 4 up."""
    return [SLANT + (k + 0.5) * BAND for k in range(-7, 4)]


def radius_at(s):
    return ORIFICE_RADIUS + s * math.cos(ANGLE) if s < SLANT else RADIUS


def expected_mean(keep):
    """The area-weighted mean of p over the made-up elements (s, theta) that keep(s, theta) takes."""
    num = den = 0.0
    for s in ring_arcs():
        for theta in ANGLES:
            if keep(s, theta):
                num += pressure_at(s, theta) * area(theta)
                den += area(theta)
    return num / den


def on_patch(centre):
    """A 38 mm patch at theta = 0 centred at arc `centre`: the test's own reading of the rule."""
    def keep(s, theta):
        signed = theta if theta <= 180.0 else theta - 360.0
        return abs(s - centre) <= PATCH_HALF and radius_at(s) * abs(math.radians(signed)) <= PATCH_HALF
    return keep


def element_at(s, theta_deg):
    """(region, x, y, z, normal into the beans) of a wall point at arc s from the orifice."""
    t = math.radians(theta_deg)
    if s < SLANT:  # the cone: z = s sin(alpha), r = r_o + s cos(alpha); the normal leans up and in
        z, r = s * math.sin(ANGLE), ORIFICE_RADIUS + s * math.cos(ANGLE)
        n = (-math.sin(ANGLE) * math.cos(t), -math.sin(ANGLE) * math.sin(t), math.cos(ANGLE))
        return 1, r * math.cos(t), r * math.sin(t), z, n
    z = Z_T + (s - SLANT)
    return 0, RADIUS * math.cos(t), RADIUS * math.sin(t), z, (-math.cos(t), -math.sin(t), 0.0)


def write_run(folder, with_loads=True, convention=("55", "to horizontal")):
    dem = os.path.join(folder, "dem")
    os.makedirs(dem)
    manifest = {"parameters": {"Geometry": {"Barrel inner diameter": "0.150", "Orifice diameter": "0.060",
                                            "Hopper angle": convention[0], "Hopper angle convention": convention[1]}}}
    with open(os.path.join(folder, "manifest.json"), "w") as f:
        json.dump(manifest, f)
    with open(os.path.join(dem, "summary.json"), "w") as f:
        json.dump({"open_time_s": 1.0, "discharge_time_s": 4.0}, f)  # middle half: t = 2-4 s
    elements = []  # (id, region, x, y, z, n, s, theta)
    for s in ring_arcs():
        for theta in ANGLES:
            region, x, y, z, n = element_at(s, theta)
            elements.append((len(elements), region, x, y, z, n, s, theta))
    gate = len(elements)  # a gate element, region -1: not the silo wall
    with open(os.path.join(dem, "wall_elements.csv"), "w") as f:
        f.write("# made-up wall\nelement_1,wall_1,centroid_x_m,centroid_y_m,centroid_z_m,normal_x_1,normal_y_1,"
                "normal_z_1,area_m2,region_1\n")
        for e, region, x, y, z, n, _, theta in elements:
            f.write(f"{e},0,{x!r},{y!r},{z!r},{n[0]!r},{n[1]!r},{n[2]!r},{area(theta)!r},{region}\n")
        f.write(f"{gate},1,0,0,0,0,0,1,1e-4,-1\n")
    # The sensor patch "B" as a run would record it: the elements of a patch centred on the transition.
    with open(os.path.join(dem, "sensor_elements.csv"), "w") as f:
        f.write("# made-up sensors\nsensor_1,element_1\n")
        for e, _, _, _, _, _, s, theta in elements:
            if on_patch(SLANT)(s, theta):
                f.write(f"1,{e}\n")
    if not with_loads:
        return elements
    with open(os.path.join(dem, "wall_loads.csv"), "w") as f:
        f.write("# made-up loads\nwindow_start_s,window_end_s,element_1,impulse_x_N_s,impulse_y_N_s,impulse_z_N_s\n")
        for k in range(21):  # windows 1.95-2.05 .. 3.95-4.05: the first and last reach outside 2-4 s
            start, end = 1.95 + 0.1 * k, 2.05 + 0.1 * k
            inside = 1 <= k <= 19
            for e, _, _, _, _, n, s, theta in elements:
                p = pressure_at(s, theta) if inside else 1e6
                j = p * area(theta) * (end - start)  # the beans push the wall against its normal
                f.write(f"{start!r},{end!r},{e},{-j * n[0]!r},{-j * n[1]!r},{-j * n[2]!r}\n")
            f.write(f"{start!r},{end!r},{gate},0,0,-5\n")
    return elements


def table(printed, first_cell):
    """The cells of the rows of the Markdown table whose first cell starts with first_cell."""
    rows = []
    for line in printed.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if line.startswith("|") and cells[0].startswith(first_cell):
            rows.append(cells)
    return rows


class WallPressureProfile(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.run_dir = os.path.join(self.tmp.name, "run")

    def tearDown(self):
        self.tmp.cleanup()

    def profile(self, *args):
        return subprocess.run([SCRIPT, self.run_dir, *args], capture_output=True, text=True)

    def test_the_ring_means_are_the_pressure_of_their_band(self):
        write_run(self.run_dir)
        done = self.profile()
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertIn("19 windows of its wall loads, 1.9 s", done.stdout)
        rows = [r for r in table(done.stdout, "0.") if len(r) == 4]
        self.assertEqual(len(rows), len(ring_arcs()))  # one per band, none holding both regions
        for row, ring in zip(rows, ring_arcs()):
            lo, hi = (float(v) for v in row[0].split("-"))
            self.assertLess(lo, ring)
            self.assertGreater(hi, ring)
            self.assertEqual(row[2], "hopper" if ring < SLANT else "barrel")
            self.assertEqual(float(row[3]), round(expected_mean(lambda s, theta: s == ring)))

    def test_a_patch_reads_the_mean_of_its_elements(self):
        write_run(self.run_dir)
        # centred on the transition, 30 mm up the barrel, and low on the cone, where the elements
        # 22.5 deg from theta = 0 lie within the patch's width at the local radius
        done = self.profile("--patch", "0", "--patch", "0.03", "--patch", "-0.065")
        self.assertEqual(done.returncode, 0, done.stderr)
        (sensor,) = table(done.stdout, "sensor B")
        self.assertEqual(float(sensor[1]), round(expected_mean(on_patch(SLANT))))
        ring_of_b = lambda s, theta: abs(s - SLANT) <= PATCH_HALF
        self.assertEqual(float(sensor[2]), round(expected_mean(ring_of_b)))
        for label, ds in (("+0 mm", 0.0), ("+30 mm", 0.03), ("-65 mm", -0.065)):
            (row,) = table(done.stdout, f"38 mm patch centred {label}")
            self.assertEqual(float(row[1]), round(expected_mean(on_patch(SLANT + ds))), label)
            self.assertEqual(float(row[2]), round(expected_mean(lambda s, theta: abs(s - SLANT - ds) <= PATCH_HALF)),
                             label)
        low = [(s, t) for s in ring_arcs() for t in ANGLES if on_patch(SLANT - 0.065)(s, t) and t != 0.0]
        self.assertTrue(low)  # the low patch does hold elements off theta = 0

    def test_the_hopper_angle_from_the_vertical_is_the_same_silo(self):
        write_run(self.run_dir)
        horizontal = self.profile("--patch", "0")
        other = os.path.join(self.tmp.name, "vertical")
        write_run(other, convention=("35", "half-angle from vertical"))
        vertical = subprocess.run([SCRIPT, other, "--patch", "0"], capture_output=True, text=True)
        self.assertEqual(vertical.returncode, 0, vertical.stderr)
        self.assertEqual(vertical.stdout.replace(other, self.run_dir), horizontal.stdout)

    def test_a_run_without_wall_loads_is_refused(self):
        write_run(self.run_dir, with_loads=False)
        done = self.profile()
        self.assertEqual(done.returncode, 2)
        self.assertIn("has no dem/wall_loads.csv", done.stderr)
        self.assertEqual(done.stdout, "")

    def test_a_window_that_holds_no_whole_window_is_refused(self):
        write_run(self.run_dir)
        done = self.profile("--window", "2.01,2.09")
        self.assertEqual(done.returncode, 2)
        self.assertIn("no window of", done.stderr)


if __name__ == "__main__":
    unittest.main()
