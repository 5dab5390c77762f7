#!/usr/bin/env python3
"""Writes the study's twelve conditions (4 moistures x 3 orifices) as case decks, soy<m>_d<o>.prm, and
the quick preset soy12_d40_quick.prm, from cases/data/soybean_properties.csv (the study's Tables 1-2).

Run from anywhere: python3 cases/paper/make_decks.py  (rewrites the decks next to this file).
python3 cases/paper/make_decks.py --validation writes the validation set instead (cases/validation/:
the same conditions with the parameters of cases/validation/parameters.csv), and with it the
single-sphere 60 % baselines of cases/diagnosis/.
Every choice the study did not measure is written into the deck with its source or reasoning."""
import csv
import math
from pathlib import Path

HERE = Path(__file__).resolve().parent
DATA = HERE.parent / "data" / "soybean_properties.csv"
DENSITY_KG_M3 = 1200  # not measured by the study: see the Bean/Density note of every deck
STEP_QUANTUM_S = 1e-5
MAX_RAYLEIGH_SHARE = 0.2


def rayleigh_time_s(radius_m, density_kg_m3, youngs_Pa, poisson):
    """dt_R = pi r sqrt(rho / G) / (0.1631 nu + 0.8766), G = E / (2 (1 + nu)), as dem/src/time_step.cpp;
    r the radius of the bean's spheres (those of a clump for 40 % and 60 %)."""
    shear = youngs_Pa / (2.0 * (1.0 + poisson))
    return math.pi * radius_m * math.sqrt(density_kg_m3 / shear) / (0.1631 * poisson + 0.8766)


def properties():
    with open(DATA) as f:
        rows = [r for r in csv.DictReader(line for line in f if not line.startswith("#"))]
    return {int(r["moisture_pct"]): r for r in rows}


def bean_volume_m3(m, row, sphere=False):
    """The model bean's volume: a sphere of d_mean (below 40 %, or `sphere`), or the union of the three-sphere clump (spheres of
    diameter sqrt(W T), the outer centres (L - d) / 2 from the middle one), as dem/src/shape.cpp builds it.
    The union by inclusion-exclusion: the lens the two outer spheres share lies inside the middle one."""
    mm = lambda key: float(row[key]) * 1e-3  # noqa: E731
    if m < 40 or sphere:
        return math.pi / 6.0 * mm("d_mean_mm") ** 3
    d = math.sqrt(mm("width_mm") * mm("thickness_mm"))
    r, a = 0.5 * d, 0.5 * (mm("length_mm") - d)
    lens = math.pi * (4 * r + a) * (2 * r - a) ** 2 / 12.0 if a < 2 * r else 0.0  # two spheres' overlap
    return 3 * (4.0 / 3.0) * math.pi * r ** 3 - 2 * lens


def derived_density_kg_m3(m, props):
    """The bean density by seed mass and dry-matter conservation during soaking: a 12 % bean of the
    kernel density DENSITY_KG_M3 and the d_mean sphere's volume holds a dry mass that soaking keeps, so
    a bean of moisture m (wet basis) weighs m_12 (1 - 0.12) / (1 - m); the model bean (bean_volume_m3)
    carries that mass. The 12 % density itself is an assumption (a typical soybean kernel)."""
    m12 = DENSITY_KG_M3 * bean_volume_m3(12, props[12])
    return m12 * (1.0 - 0.12) / (1.0 - m / 100.0) / bean_volume_m3(m, props[m])


def deck(m, orifice_mm, row, quick=False, calibrated=None, fill_count=None, sphere=False):
    """One condition's deck. `calibrated`: the validation set's parameter row (density, bean-on-bean
    friction and rolling friction, with the notes that say where they come from) instead of the
    literature values; `fill_count`: a reduced charge of that many beans (the quick preset: 1500);
    `sphere`: single spheres of d_mean at any moisture, of the clump's bean mass (a baseline that leaves
    the shape out, for `silo diagnose`)."""
    mm = lambda key: float(row[key]) * 1e-3  # noqa: E731  (lengths are in mm in the table)
    clump = m >= 40 and not sphere
    fill_count = 1500 if quick and fill_count is None else fill_count
    youngs = float(row["youngs_MPa"]) * 1e6
    reduced = 5e7 if youngs > 5e7 else 0.0
    name = f"soy{m}_d{orifice_mm}" + ("_quick" if quick else "")
    shape_note = (
        f"# {m} % beans, sphericity {row['sphericity_pct']} %: elongated by soaking, so three-sphere clumps\n"
        "  # sized to the measured length, width and thickness (the study's choice for 60 %; used for 40 %\n"
        "  # too, whose beans are as elongated: L/W 1.34)."
        if clump else
        f"# {m} % beans, sphericity {row['sphericity_pct']} %: single spheres of the geometric mean diameter,\n"
        + ("  # as the study modelled them; length, width and thickness are used by a clump only." if m < 40 else
           "  # NOT the study's choice (it used clumps at 60 %): a baseline without the elongation, for silo diagnose."))
    stiffness_note = (
        f"# Measured E = {row['youngs_MPa']} MPa is above 5e7 Pa: reduced to 5e7 (Rayleigh step 1.02e-4 s at\n"
        "  # 12 %; the flow rate moves under 1.5 % from 1e7 to 2.5e8, bench/run-stiffness-check). The static\n"
        "  # wall pressures do depend on it (sensor B +24 % from 5e7 to 2.5e8, results/bench/stiffness_check.txt):\n"
        "  # a lower bound here, not a result."
        if reduced else
        f"# Measured E = {row['youngs_MPa']} MPa is already below 5e7 Pa: used as measured (0 = no reduction).")
    # The time step: the longest multiple of 1e-5 s within a fifth of the bean's Rayleigh time. The
    # reduced beans (12 %, 20 %, 60 %) step at 2e-5 s, 17-20 % of theirs; the soft 40 % beans, used
    # as measured, have a Rayleigh time twice as long, and their 44,000 spheres (soy40_d60) make them
    # the costliest decks: they step at 4e-5 s.
    bean_radius = 0.5 * (math.sqrt(mm("width_mm") * mm("thickness_mm")) if clump else mm("d_mean_mm"))
    # (the paper decks' density: the time step does not change with the validation set's density)
    t_rayleigh = rayleigh_time_s(bean_radius, DENSITY_KG_M3, reduced or youngs, float(row["poisson"]))
    steps = math.floor(MAX_RAYLEIGH_SHARE * t_rayleigh / STEP_QUANTUM_S + 1e-9)
    if steps < 1:
        raise ValueError(f"{m} % beans: a fifth of the Rayleigh time, {MAX_RAYLEIGH_SHARE * t_rayleigh:.3g} s, "
                         f"is below the {STEP_QUANTUM_S:g} s quantum of the decks' time steps")
    time_step = f"{steps}e-5"
    share = lambda dt: f"{100 * dt / t_rayleigh:.1f} %"  # noqa: E731
    step_note = (
        f"  # {time_step} s = {share(steps * STEP_QUANTUM_S)} of the Rayleigh time of these soft beans (2e-5 s would be {share(2e-5)}), the share the\n"
        "  # other moistures' decks step at. bench/run-timestep-check (results/bench/timestep_check_soy40_d60.txt,\n"
        "  # 2000 beans, 3 seeds each): the flow rate 1.8 % lower at 4e-5 than at 2e-5 (1.5 seed standard\n"
        "  # deviations), sensor B at rest 1.5 higher; the discharge time and sensor A within the scatter.\n"
        if time_step == "4e-5" else "")  # what run-timestep-check measured, for the step it measured
    fill = (("  # Quick preset: 1500 beans (about 0.46 kg) instead of the study's 7 kg, so a run takes about a\n"
             "  # minute on a 2-core machine; Fill mass is then not used.\n" if quick and fill_count == 1500 else
             f"  # A reduced charge of {fill_count} beans instead of the study's 7 kg (see cases/validation/README.md);\n"
             "  # Fill mass, the study's charge, is then not used.\n") +
            f"  set Fill count             = {fill_count}\n"
            "  set Fill mass              = 7\n"
            "  set Insertion rate         = 3000\n") if fill_count else (
            "  # The study's charge: about 7 kg of beans, poured at 4000 beans per second.\n"
            "  set Fill count             = 0\n"
            "  set Fill mass              = 7\n"
            "  set Insertion rate         = 4000\n")
    max_discharge = 20 if fill_count else 120
    snapshots = 0.1 if quick else 0 if calibrated else 0.5  # the validation set's runs keep no snapshots
    density, friction, rolling = DENSITY_KG_M3, 0.45, 0.05
    density_note = ("# Density: NOT measured by the study. 1200 kg/m3 (a typical soybean kernel) at every moisture: an\n"
                    "  # assumption; it sets the bean mass, so the discharged mass scales with it.")
    friction_note = ("# NOT measured by the study: bean-on-bean sliding and rolling friction. 0.45 and 0.05 are the\n"
                     "  # single-sphere soybean calibration of Boac, Casada, Maghirang and Harner (Trans. ASABE 53(4),\n"
                     "  # 1201, 2010: bulk density and angle of repose of dry beans); kept at every moisture for want of a\n"
                     "  # wet-bean value. The first thing a calibration against the 12 % and 60 % outcomes would move.")
    generator = "cases/paper/make_decks.py"
    title = " (quick preset: reduced charge)" if quick else ""
    if calibrated:
        density, friction, rolling = calibrated["density_kg_m3"], calibrated["pp_friction"], calibrated["pp_rolling_friction"]
        density_note = ("# Density: not measured by the study; the validation procedure's (cases/validation/README.md):\n"
                        f"  # {calibrated['density_source']}.")
        friction_note = ("# Bean-on-bean sliding and rolling friction: not measured by the study; the validation\n"
                         f"  # procedure's (cases/validation/README.md): {calibrated['friction_source']}.")
        generator = "cases/paper/make_decks.py --validation"
        title = " (validation set" + (f", reduced charge of {fill_count} beans)" if fill_count else ")")
        if sphere and m >= 40:
            # The same bean mass in the d_mean sphere as in the clump the parameter row is for.
            density *= bean_volume_m3(m, row) / bean_volume_m3(m, row, sphere=True)
            density_note += ("\n  # Scaled to the d_mean sphere's volume from the clump's (the same bean mass: "
                             f"{calibrated['density_kg_m3']:.6g} kg/m3 in the clump).")
            title = title[:-1] + ", single spheres: a baseline that leaves the shape out)"

    return f"""# The study's {m} % moisture / {orifice_mm} mm orifice condition{title}.
#
# Processes 2022, 10(12), 2622 (shared/BRIEF.md). Measured bean properties: the {m} % row of
# cases/data/soybean_properties.csv. Written by {generator}: edit that, not this file.
# Units are SI (m, kg, s, Pa) unless an entry says otherwise (angles in deg, moisture in %).

subsection Run
  set Seed              = 1
  set Threads           = 0
  set Progress interval = 10
end

subsection Geometry
  # The rig: 500 mm vertical wall, conical hopper at 55 deg to the horizontal (read as the wall's
  # inclination: a 35 deg half-angle), {orifice_mm} mm orifice. Barrel 150 mm and 3 mm acrylic walls
  # are assumptions (not stated by the study; 150 mm holds its 7 kg at 720-750 kg/m3).
  set Barrel height           = 0.500
  set Hopper angle            = 55
  set Hopper angle convention = to horizontal
  set Orifice diameter        = {orifice_mm / 1000:.3f}
  set Barrel inner diameter   = 0.150
  set Barrel wall thickness   = 0.003
  set Hopper wall thickness   = 0.003
  set Wall mesh                = generated
  set Wall mesh length unit    = 1
  set Circumferential segments = 64
end

subsection Bean
  {shape_note}
  set Moisture content = {m}
  set Shape            = {'clump' if clump else 'sphere'}
  set Diameter         = {mm('d_mean_mm'):.5f}
  set Length           = {mm('length_mm'):.5f}
  set Width            = {mm('width_mm'):.5f}
  set Thickness        = {mm('thickness_mm'):.5f}
  # Plate compression, {m} % row: E = {row['youngs_MPa']} MPa (sd {row['youngs_sd']}), Poisson {row['poisson']} (sd {row['poisson_sd']}).
  set Young's modulus  = {youngs:.6g}
  set Poisson's ratio  = {row['poisson']}
  {density_note}
  set Density          = {density:.6g}
end

subsection Wall material
  # Acrylic (PMMA), extruded tube: handbook values, not measured by the study.
  set Density         = 1190
  set Young's modulus = 3.3e9
  set Poisson's ratio = 0.37
end

subsection Particle-particle
  # Restitution: the study's pendulum value for bean on bean, {m} % row: {row['cor_pp']} (sd {row['cor_pp_sd']}).
  set Restitution      = {row['cor_pp']}
  {friction_note}
  set Friction         = {friction:.6g}
  set Rolling friction = {rolling:.6g}
end

subsection Particle-wall
  # Measured on acrylic, {m} % row: drop-test restitution {row['cor_pw']} (sd {row['cor_pw_sd']}), tilting-plane static
  # friction {row['friction_static_pw']} (sd {row['friction_static_pw_sd']}), roll-out rolling friction {row['friction_rolling_pw']} (sd {row['friction_rolling_pw_sd']}).
  set Restitution      = {row['cor_pw']}
  set Friction         = {row['friction_static_pw']}
  set Rolling friction = {row['friction_rolling_pw']}
end

subsection Contact model
  # Hertz-Mindlin no-slip as in the study; rolling resistance type A (constant torque, EDEM's
  # default); the damping ratio is used by type C only.
  set Normal-tangential law = hertz-mindlin
  set Rolling resistance    = type A
  set Rolling damping ratio = 0.3
end

subsection Integration
  {stiffness_note}
  set Reduced Young's modulus = {reduced:.6g}
{step_note}  set Time step               = {time_step}
  set Gravity                 = 9.81
  set Verlet skin             = 0.4
end

subsection Procedure
{fill}  set Settled kinetic energy = 1e-7
  set Maximum settle time    = 5
  set Rest time              = 0.1
  set Gate                   = slide
  set Gate speed             = 0.5
  # Jammed when no bean leaves for 2 s; done when no bean is left.
  set Maximum discharge time = {max_discharge}
  set Jam time               = 2
  set Empty fraction         = 0
end

subsection Output
  set Snapshot interval  = {snapshots}
  set Load cell interval = 0.01
  set Sensor interval    = 0.01
  set Wall load window   = 0.1
end
""" + (QUICK_SHELL if quick else "")


# The quick preset's shell: degree 3 keeps `silo run` on it within a few minutes.
QUICK_SHELL = """
subsection Shell model
  # Quick preset: degree 3 (75k DoFs) instead of the default 4 (133k), so that `silo run` stays within
  # a few minutes on a 2-core machine. On this preset's DEM loads degree 3 gave the same governing case
  # and location, and utilizations within 0.6-6 % of degree 4 (silo check at 038d82b, 2026-12-18).
  set Degree = 3
end
"""


def decks():
    """deck file name -> its text: the twelve conditions and the quick preset."""
    props = properties()
    out = {f"soy{m}_d{o}.prm": deck(m, o, props[m]) for m in (12, 20, 40, 60) for o in (40, 50, 60)}
    out["soy12_d40_quick.prm"] = deck(12, 40, props[12], quick=True)
    return out


VALIDATION = HERE.parent / "validation"
REDUCED_FILL_COUNT = 1500  # the validation set's reduced charges (flow rates: cases/validation/README.md)
QUICK_FILL_COUNT = 200     # `silo validate --quick` (CI): a smoke test of the procedure, not a result


def validation_parameters():
    """moisture -> the validation set's parameter row (cases/validation/parameters.csv)."""
    with open(VALIDATION / "parameters.csv") as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    out = {}
    for r in rows:
        out[int(r["moisture_pct"])] = {
            "density_kg_m3": float(r["density_kg_m3"]), "pp_friction": float(r["pp_friction"]),
            "pp_rolling_friction": float(r["pp_rolling_friction"]),
            "density_source": r["density_source"], "friction_source": r["friction_source"]}
    return out


def validation_decks():
    """path relative to cases/validation -> text: the twelve conditions with the calibrated parameters,
    as full 7 kg charges, reduced charges (reduced/) and the CI's tiny ones (quick/)."""
    props, cal = properties(), validation_parameters()
    out = {}
    for m in (12, 20, 40, 60):
        for o in (40, 50, 60):
            out[f"soy{m}_d{o}.prm"] = deck(m, o, props[m], calibrated=cal[m])
            out[f"reduced/soy{m}_d{o}.prm"] = deck(m, o, props[m], calibrated=cal[m], fill_count=REDUCED_FILL_COUNT)
            out[f"quick/soy{m}_d{o}.prm"] = deck(m, o, props[m], calibrated=cal[m], fill_count=QUICK_FILL_COUNT)
    return out


DIAGNOSIS = HERE.parent / "diagnosis"


def diagnosis_decks():
    """file name -> text: the single-sphere baselines of the 60 % conditions that `silo diagnose` holds to
    the study's outcomes (cases/recordings/study60_d*). Full charges with the validation set's
    parameters, since a reduced charge's rate is not the 7 kg bed's (cases/validation/README.md, step 3).
    Not in cases/validation/, whose every deck `silo validate --cases` takes."""
    props, cal = properties(), validation_parameters()
    out = {f"soy60_d{o}_sphere.prm": deck(60, o, props[60], calibrated=cal[60], sphere=True) for o in (40, 50, 60)}
    # The 40 mm jam alone on a reduced charge (cases/recordings/study60_d40_jam): whether the beans
    # arch over the orifice when it opens is settled at the orifice, which a reduced charge's bed
    # loads as the 7 kg bed does once Janssen's saturation has set in; the rate is not held to it.
    out["reduced/soy60_d40_sphere.prm"] = deck(60, 40, props[60], calibrated=cal[60], sphere=True,
                                               fill_count=REDUCED_FILL_COUNT)
    return out


def main():
    import sys
    if sys.argv[1:] == ["--validation"]:
        written = validation_decks()
        for name, text in written.items():
            (VALIDATION / name).parent.mkdir(parents=True, exist_ok=True)
            (VALIDATION / name).write_text(text)
        print(f"wrote {len(written)} decks in {VALIDATION}")
        diagnosis = diagnosis_decks()
        for name, text in diagnosis.items():
            (DIAGNOSIS / name).parent.mkdir(parents=True, exist_ok=True)
            (DIAGNOSIS / name).write_text(text)
        print(f"wrote {len(diagnosis)} decks in {DIAGNOSIS}")
        return
    if sys.argv[1:]:
        sys.exit("usage: make_decks.py [--validation]")
    for name, text in decks().items():
        (HERE / name).write_text(text)
    print(f"wrote 13 decks in {HERE}")


if __name__ == "__main__":
    main()
