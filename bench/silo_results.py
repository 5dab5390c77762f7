"""Readers of a `silo dem` output folder, shared by the bench scripts that tabulate runs.

A run folder holds dem/summary.json (the run's figures), dem/wall_sensors.csv (the sensors A-E,
one sample per averaging interval) and dem/rest_wall_profile.csv (the wall in bands at rest). The
windows here are the ones every table of results/ uses, so that two tables of one run agree:

    rest       the last 0.1 s before the gate opened;
    discharge  the middle half of the discharge: open + 25 % .. open + 75 % of the discharge time.

A wall-sensor sample at time t is the mean over (t - interval, t], so a window (lo, hi] takes the
samples whose time lies in it. The sample times carry the round-off of summed time steps, either
way (1.3 s is written 1.2999999999993532, 0.9 s may be 0.9000000000006185), so both ends are moved
up by TIME_TOLERANCE_S, far below the 10 ms interval and far above the round-off: a sample written
just above a window's lower end on the grid is the one before the window, and is left out.
"""
import csv
import json
import os
import platform

TIME_TOLERANCE_S = 1e-6
SENSORS = "ABCDE"


def machine():
    """The machine in words, for a table's header: system, cores, CPU model."""
    cpu = ""
    with open("/proc/cpuinfo") as f:
        for line in f:
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    return f"{platform.system()} {platform.release()} {platform.machine()}, {os.cpu_count()} cores, {cpu}"


def read_csv(path):
    """The rows of one of the run's CSV files as dicts of strings (comment lines '#' skipped)."""
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def summary(run_dir):
    with open(os.path.join(run_dir, "dem", "summary.json")) as f:
        return json.load(f)


def wall_sensor_samples(run_dir):
    """dem/wall_sensors.csv as a list of dicts of floats (time_s, A_Pa, ..., E_shear_Pa)."""
    return [{k: float(v) for k, v in r.items()} for r in read_csv(os.path.join(run_dir, "dem", "wall_sensors.csv"))]


def rest_window(s, duration_s=0.1):
    """(lo, hi) of the `duration_s` before the gate opened, from a run's summary."""
    return s["open_time_s"] - duration_s, s["open_time_s"]


def discharge_middle_window(s):
    """(lo, hi) of the middle half of the discharge, from a run's summary."""
    t_open, t_dis = s["open_time_s"], s["discharge_time_s"]
    return t_open + 0.25 * t_dis, t_open + 0.75 * t_dis


def in_window(samples, window):
    lo, hi = window
    return [r for r in samples if lo + TIME_TOLERANCE_S < r["time_s"] <= hi + TIME_TOLERANCE_S]


def window_mean(samples, column, window):
    """Mean of `column` over the samples in `window`; NaN when none falls in it."""
    v = [r[column] for r in in_window(samples, window)]
    return sum(v) / len(v) if v else float("nan")


def mass_profile(run_dir):
    """dem/mass.csv as two lists: the time since the gate opened (s) and the mass discharged (kg)."""
    rows = read_csv(os.path.join(run_dir, "dem", "mass.csv"))
    return [float(r["time_s"]) for r in rows], [float(r["discharged_kg"]) for r in rows]


def time_of_discharged(times, masses, m):
    """When the load cell first read `m` kg, interpolated linearly between its samples; None if never."""
    for i in range(1, len(masses)):
        if masses[i] >= m:
            if masses[i] <= masses[i - 1]:
                return times[i]
            return times[i - 1] + (m - masses[i - 1]) / (masses[i] - masses[i - 1]) * (times[i] - times[i - 1])
    return None


def rate_by_discharged_share(times, masses, windows=10):
    """The flow rate (kg/s) in `windows` equal shares of the discharged mass, first to last: share k
    runs from k / windows to (k + 1) / windows of the final reading, and its rate is its mass over
    the time the load cell took to pass it. A constant rate, the steady discharge of a bed whose
    weight the walls carry (Janssen), gives equal shares; a rate that falls share by share is a
    discharge driven by the head, as a liquid's (Torricelli)."""
    total = masses[-1] if masses else 0.0
    if total <= 0:
        return []
    # (min: total * k / windows may round above the last reading, which the cell never reached)
    edges = [time_of_discharged(times, masses, min(total * k / windows, total)) for k in range(windows + 1)]
    return [total / windows / (b - a) if a is not None and b is not None and b > a else float("nan")
            for a, b in zip(edges, edges[1:])]


def load_cell_until(times, masses, until_s):
    """The load cell as a run whose deck stopped it at Maximum discharge time = until_s would have
    read it: the samples up to and including the first at or after until_s (silo checks its time
    limit at each sample, after writing it). Returns (times, masses, cut): cut is True when the
    run's own samples went on beyond that one (it was still going, or its stop came later)."""
    for i, t in enumerate(times):
        if t >= until_s:
            return times[:i + 1], masses[:i + 1], i + 1 < len(times)
    return times, masses, False


def steady_rate(times, masses):
    """The least-squares slope (kg/s) of the load cell over 20-80 % of the mass discharged, as
    silo's steady_flow_rate takes it (dem/src/silo_discharge.cpp); 0 with fewer than two samples
    in the window."""
    if not masses:
        return 0.0
    total = max(masses)
    window = [(t, m) for t, m in zip(times, masses) if 0.2 * total <= m <= 0.8 * total]
    n = len(window)
    st, sm = sum(t for t, _ in window), sum(m for _, m in window)
    stt, stm = sum(t * t for t, _ in window), sum(t * m for t, m in window)
    denom = n * stt - st * st
    return (n * stm - st * sm) / denom if n >= 2 and denom > 0 else 0.0


def deck_entry(parameters, path):
    """The value (a string, as the deck spells it) of the entry `path` ("Section/Entry",
    "Section/Subsection/Entry") in a run manifest's "parameters"; None if the deck has no such entry."""
    node = parameters
    for part in path.split("/"):
        if not isinstance(node, dict) or part not in node:
            return None
        node = node[part]
    return None if isinstance(node, dict) else node


def campaign_conditions(folder):
    """The conditions of a `silo validate` folder: the folders of runs/ (validate makes one for
    every condition of its set before the first run starts)."""
    runs_dir = os.path.join(folder, "runs")
    if not os.path.isdir(runs_dir):
        raise FileNotFoundError(f"{folder}: no runs/ folder (not a silo validate output folder)")
    return sorted(c for c in os.listdir(runs_dir) if os.path.isdir(os.path.join(runs_dir, c)))


def campaign_runs(folder):
    """The runs of a `silo validate` folder (a bench/validation-campaign OUT, or the record of one
    in results/validation/): folder/runs/<condition>/seed<k>/, sorted, each as a dict with
    condition, seed, run_dir, parameters (the manifest's deck) and summary (None while the run has
    not finished: a run at its checkpoint has no dem/summary.json yet). A run folder without a
    manifest is one that has not written one yet (silo dem writes it at a stop or the end), and is
    left out: campaign_conditions and campaign_seeds say which runs a folder should hold."""
    out = []
    for condition in campaign_conditions(folder):
        cdir = os.path.join(folder, "runs", condition)
        for name in sorted(os.listdir(cdir)):
            run_dir = os.path.join(cdir, name)
            manifest = os.path.join(run_dir, "manifest.json")
            if not (name.startswith("seed") and name[4:].isdigit() and os.path.isfile(manifest)):
                continue
            with open(manifest) as f:
                m = json.load(f)
            has_summary = os.path.isfile(os.path.join(run_dir, "dem", "summary.json"))
            out.append({"condition": condition, "seed": int(name[4:]), "run_dir": run_dir,
                        "parameters": m.get("parameters", {}), "summary": summary(run_dir) if has_summary else None})
    return out


def campaign_seeds(folder):
    """(seeds, {condition: seeds}) a `silo validate` folder was run with (--seeds, --seeds-for): from
    its manifest.json, or, in a campaign's record (which keeps no manifest), from the last sitting's
    command in its campaign.log; None when neither says."""
    manifest = os.path.join(folder, "manifest.json")
    if os.path.isfile(manifest):
        with open(manifest) as f:
            m = json.load(f)
        if "seeds" in m:
            return int(m["seeds"]), {k: int(v) for k, v in m.get("seeds_for", {}).items()}
    log = os.path.join(folder, "campaign.log")
    command = None
    if os.path.isfile(log):
        with open(log) as f:
            command = ([line.split() for line in f if line.startswith("# ") and " validate " in line] or [None])[-1]
    if not command or "--seeds" not in command:
        return None
    seeds = int(command[command.index("--seeds") + 1])
    seeds_for = {}
    if "--seeds-for" in command:
        for entry in command[command.index("--seeds-for") + 1].split(","):
            name, n = entry.split("=")
            seeds_for[name] = int(n)
    return seeds, seeds_for


def outcome(s, legacy_residue_fraction=0.01):
    """How the run ended, as its summary says it (the binary applies Procedure/Jam residue fraction):
    residue (flow stopped with a few beans left), jammed, emptied or time-limit. Where the summary
    has stopped_with_residue, it alone decides between residue and jammed (the run knew its deck's
    fraction); a summary written before the binary had the rule is judged by it here, with the
    rule's default fraction of the charge."""
    if "stopped_with_residue" in s:
        residue = s["stopped_with_residue"]
    else:
        share = s["remaining_mass_kg"] / s["charged_mass_kg"] if s["charged_mass_kg"] > 0 else 0.0
        residue = s["jammed"] and share <= legacy_residue_fraction
    if residue:
        return "residue"
    if s["jammed"]:
        return "jammed"
    if s.get("emptied", s["remaining_count"] == 0):
        return "emptied"
    return "time-limit"
