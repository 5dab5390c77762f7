"""bench/wall-pressure-profile on a made-up run: rings of wall elements on the exact meridian of the
default silo (60 mm orifice), loaded by a pressure linear in arc length and half as large again at
theta = 0 as its ring mean, p(s, theta) = (100 + 2000 s)(1 + cos(theta) / 2) Pa, over the windows of
the discharge's middle half, and by a far larger one in the windows outside it; the ring means, the
recorded sensor patch and a --patch must read p at their elements, exactly."""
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
ANGLES = [45.0 * j for j in range(8)]  # 45 deg apart: at r >= 0.03 m, 24 mm of arc or more from theta = 0
AREA = 1e-4


def pressure(s):
    """The ring mean at arc s: the cosine term sums to zero over the eight angles."""
    return 100.0 + 2000.0 * s


def pressure_at(s, theta_deg):
    return pressure(s) * (1.0 + 0.5 * math.cos(math.radians(theta_deg)))


def ring_arcs():
    """One ring at the middle of each band, counted from the transition: 4 bands down, 4 up."""
    return [SLANT + (k + 0.5) * BAND for k in range(-4, 4)]


def element_at(s, theta_deg):
    """(region, x, y, z, normal into the beans) of a wall point at arc s from the orifice."""
    t = math.radians(theta_deg)
    if s < SLANT:  # the cone: z = s sin(alpha), r = r_o + s cos(alpha); the normal leans up and in
        z, r = s * math.sin(ANGLE), ORIFICE_RADIUS + s * math.cos(ANGLE)
        n = (-math.sin(ANGLE) * math.cos(t), -math.sin(ANGLE) * math.sin(t), math.cos(ANGLE))
        return 1, r * math.cos(t), r * math.sin(t), z, n
    z = Z_T + (s - SLANT)
    return 0, RADIUS * math.cos(t), RADIUS * math.sin(t), z, (-math.cos(t), -math.sin(t), 0.0)


def write_run(folder, with_loads=True):
    dem = os.path.join(folder, "dem")
    os.makedirs(dem)
    manifest = {"parameters": {"Geometry": {"Barrel inner diameter": "0.150", "Orifice diameter": "0.060",
                                            "Hopper angle": "55", "Hopper angle convention": "to horizontal"}}}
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
        for e, region, x, y, z, n, _, _ in elements:
            f.write(f"{e},0,{x!r},{y!r},{z!r},{n[0]!r},{n[1]!r},{n[2]!r},{AREA!r},{region}\n")
        f.write(f"{gate},1,0,0,0,0,0,1,{AREA!r},-1\n")
    # The sensor patch "B" as a run would record it: the theta = 0 elements of the four rings within
    # 19 mm of arc of the transition.
    with open(os.path.join(dem, "sensor_elements.csv"), "w") as f:
        f.write("# made-up sensors\nsensor_1,element_1\n")
        for e, _, _, _, _, _, s, theta in elements:
            if abs(s - SLANT) <= 0.019 and theta == 0.0:
                f.write(f"1,{e}\n")
    if not with_loads:
        return elements
    with open(os.path.join(dem, "wall_loads.csv"), "w") as f:
        f.write("# made-up loads\nwindow_start_s,window_end_s,element_1,impulse_x_N_s,impulse_y_N_s,impulse_z_N_s\n")
        for k in range(19, 41):  # windows 1.9-2.0 .. 4.0-4.1: the first and last lie outside 2-4 s
            start, end = 0.1 * k, 0.1 * (k + 1)
            inside = 20 <= k < 40
            for e, _, _, _, _, n, s, theta in elements:
                p = pressure_at(s, theta) if inside else 1e6
                j = p * AREA * (end - start)  # the beans push the wall against its normal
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
        self.assertIn("20 windows of its wall loads, 2 s", done.stdout)
        rows = [r for r in table(done.stdout, "0.") if len(r) == 4]
        self.assertEqual(len(rows), 8)  # one per band, none holding both regions
        for row, s in zip(rows, ring_arcs()):
            lo, hi = (float(v) for v in row[0].split("-"))
            self.assertLess(lo, s)
            self.assertGreater(hi, s)
            self.assertEqual(row[2], "hopper" if s < SLANT else "barrel")
            self.assertEqual(float(row[3]), round(pressure(s)))

    def test_a_patch_reads_the_mean_of_its_elements(self):
        write_run(self.run_dir)
        done = self.profile("--patch", "0", "--patch", "0.03")
        self.assertEqual(done.returncode, 0, done.stderr)
        near = [s for s in ring_arcs() if abs(s - SLANT) <= 0.019]  # the four rings at -15 .. +15 mm
        expected = sum(pressure(s) for s in near) / len(near)
        (sensor,) = table(done.stdout, "sensor B")
        self.assertEqual(float(sensor[1]), round(1.5 * expected))  # at theta = 0
        self.assertEqual(float(sensor[2]), round(expected))  # its ring: the same rings all round
        (centred,) = table(done.stdout, "38 mm patch centred +0 mm")
        self.assertEqual([float(v) for v in centred[1:]], [round(1.5 * expected), round(expected)])
        # 30 mm up the barrel: the rings at +25 and +35 mm (and +15 mm, 15 mm from its centre)
        (up,) = table(done.stdout, "38 mm patch centred +30 mm")
        above = [s for s in ring_arcs() if abs(s - SLANT - 0.03) <= 0.019]
        self.assertEqual(len(above), 3)
        self.assertEqual(float(up[1]), round(1.5 * sum(pressure(s) for s in above) / 3))
        self.assertEqual(float(up[2]), round(sum(pressure(s) for s in above) / 3))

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
