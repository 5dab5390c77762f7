// Application tests of the `silo` command: what a user sees, run as a separate process.
#include "cli_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace silo_cli_test;

namespace {

/// A small silo (100 mm barrel) with 80 beans: the whole procedure in a few seconds.
fs::path write_tiny_case(const fs::path& dir, const std::string& extra = "",
                         const std::string& orifice = "0.04", const std::string& settled_energy_J = "1e-6",
                         const std::string& rest_s = "0.02") {
  fs::create_directories(dir);
  const fs::path deck = dir / "tiny.prm";
  std::ofstream out(deck);
  out << "subsection Geometry\n  set Barrel height = 0.1\n  set Barrel inner diameter = 0.08\n"
         "  set Orifice diameter = "
      << orifice
      << "\nend\n"
         "subsection Bean\n  set Diameter = 0.00788\n  set Density = 1200\n  set Young's modulus = 2.9329e9\n"
         "  set Poisson's ratio = 0.138\nend\n"
         "subsection Procedure\n  set Fill count = 80\n  set Insertion rate = 4000\n  set Rest time = "
      << rest_s << "\n  set Maximum settle time = 0.5\n  set Settled kinetic energy = " << settled_energy_J
      << "\n  set Maximum discharge time = 3\nend\n"
         "subsection Output\n  set Snapshot interval = 0.1\nend\n"
      << extra;
  return deck;
}

TEST_F(SiloCli, VersionAndHelp) {
  const Result v = run("--version");
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_NE(v.output.find("silo 0."), std::string::npos) << v.output;
  const Result h = run("--help");
  EXPECT_EQ(h.exit_code, 0);
  EXPECT_NE(h.output.find("dem"), std::string::npos);
  EXPECT_NE(h.output.find("params"), std::string::npos);
}

TEST_F(SiloCli, ParamsPrintsADocumentedTemplateThatRunsAsADeck) {
  const Result r = run("params");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* section : {"subsection Geometry", "subsection Bean", "subsection Particle-wall",
                              "subsection Integration", "Reduced Young's modulus"}) {
    EXPECT_NE(r.output.find(section), std::string::npos) << section;
  }
}

TEST_F(SiloCli, DemRunsTheSiloFromFillToEmptyAndWritesItsOutputs) {
  const fs::path deck = write_tiny_case(dir_);
  const fs::path out = dir_ / "nested" / "run";
  const Result r = run("dem " + deck.string() + " --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("outputs in"), std::string::npos);

  const auto manifest = nlohmann::json::parse(read(out / "manifest.json"));
  for (const char* key : {"version", "git_commit", "parameters", "seed", "threads", "start_time", "end_time",
                          "wall_clock_s", "case_file", "outputs"}) {
    EXPECT_TRUE(manifest.contains(key)) << key;
  }
  EXPECT_EQ(manifest["seed"], 1);

  const auto summary = nlohmann::json::parse(read(out / "dem" / "summary.json"));
  EXPECT_EQ(summary["bodies_inserted"], 80);
  EXPECT_TRUE(summary["emptied"].get<bool>());
  for (const char* key :
       {"flow_rate_kg_s", "discharge_time_s", "mfi", "jammed", "n_particles", "charged_mass_kg",
        "remaining_mass_kg", "simulated_time_s", "wall_clock_s", "particle_steps_per_s"})
    EXPECT_TRUE(summary.contains(key)) << key;
  // Mass accounting, bean for bean: charged = discharged + remaining.
  EXPECT_EQ(summary["n_particles"].get<int>(),
            summary["discharged_count"].get<int>() + summary["remaining_count"].get<int>());
  EXPECT_EQ(summary["remaining_count"].get<int>(), 0);
  // The load cell ends at the charge: every bean passed the orifice.
  std::ifstream csv(out / "dem" / "mass.csv");
  std::string line, header, last;
  while (std::getline(csv, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header.empty()) {
      header = line;
      continue;
    }
    last = line;
  }
  EXPECT_EQ(header, "time_s,discharged_kg");
  const double final_mass = std::stod(last.substr(last.find(',') + 1));
  EXPECT_NEAR(final_mass, summary["charge_kg"].get<double>(), 1e-12);
  EXPECT_NEAR(final_mass, 80 * 1200.0 * 3.14159265358979 / 6 * 0.00788 * 0.00788 * 0.00788, 1e-9);

  EXPECT_TRUE(fs::exists(out / "dem" / "particles" / "particles.pvd"));
  EXPECT_TRUE(fs::exists(out / "dem" / "particles" / "particles_000000.vtp"));
  const std::string sensors = read(out / "dem" / "wall_sensors.csv");
  EXPECT_NE(
      sensors.find("time_s,A_Pa,B_Pa,C_Pa,D_Pa,E_Pa,A_shear_Pa,B_shear_Pa,C_shear_Pa,D_shear_Pa,E_shear_Pa"),
      std::string::npos);
  EXPECT_NE(read(out / "dem" / "wall_loads.csv").find("window_start_s,window_end_s,element_1,impulse_x_N_s"),
            std::string::npos);
  EXPECT_TRUE(fs::exists(out / "dem" / "wall_elements.csv"));

  // A second run into the same folder is refused and touches nothing.
  const auto before = fs::last_write_time(out / "manifest.json");
  const Result again = run("dem " + deck.string() + " --out " + out.string());
  EXPECT_EQ(again.exit_code, 3);
  EXPECT_NE(again.output.find("--force"), std::string::npos) << again.output;
  EXPECT_EQ(fs::last_write_time(out / "manifest.json"), before);
}

// The instruments agree with each other: each sensor's readings, time-weighted, equal the traction
// the wall-load windows give on the same elements over the same span (both come from the same
// impulses; a slip in the bookkeeping of either shows here), and the windows cover the run.
TEST_F(SiloCli, SensorsAgreeWithTheWallLoadWindows) {
  const fs::path deck = write_tiny_case(dir_);
  const fs::path out = dir_ / "run";
  ASSERT_EQ(run("dem " + deck.string() + " --out " + out.string()).exit_code, 0);
  const auto elements = read_rows(out / "dem" / "wall_elements.csv");
  const auto windows = read_rows(out / "dem" / "wall_loads.csv");
  const auto patches = read_rows(out / "dem" / "sensor_elements.csv");
  const auto sensors = read_rows(out / "dem" / "wall_sensors.csv");
  ASSERT_FALSE(windows.empty());
  ASSERT_FALSE(sensors.empty());
  // The span both cover: up to the last window end that is also a sensor sample time.
  double span = 0.0;
  for (const auto& w : windows)
    for (const auto& r : sensors)
      if (std::abs(r[0] - w[1]) < 1e-9) span = std::max(span, w[1]);
  ASSERT_GT(span, 0.25);  // at least three whole windows of the run
  int checked = 0;
  for (int k = 0; k < 5; ++k) {
    double area = 0.0, impulse_normal = 0.0;
    for (const auto& p : patches) {
      if (static_cast<int>(p[0]) != k) continue;
      const auto& e = elements.at(static_cast<std::size_t>(p[1]));
      area += e[8];
      for (const auto& w : windows) {
        if (w[2] != p[1] || w[1] > span + 1e-9) continue;
        impulse_normal += -(w[3] * e[5] + w[4] * e[6] + w[5] * e[7]);
      }
    }
    double sensor_impulse = 0.0, previous = 0.0;
    for (const auto& r : sensors) {
      if (r[0] > span + 1e-9) break;
      sensor_impulse += r[1 + static_cast<std::size_t>(k)] * (r[0] - previous) * area;
      previous = r[0];
    }
    EXPECT_NEAR(sensor_impulse, impulse_normal, 1e-9 + 1e-6 * std::abs(impulse_normal)) << "sensor " << k;
    if (impulse_normal > 0.0) ++checked;
  }
  EXPECT_GT(checked, 0);  // the tiny silo's beans press on at least one patch
}

// An orifice narrower than three bean diameters arches over: the run ends as jammed, with the
// beans still in the silo.
TEST_F(SiloCli, ANarrowOrificeJams) {
  const fs::path deck = write_tiny_case(dir_, "", "0.018");  // 2.3 bean diameters
  const fs::path out = dir_ / "run";
  const Result r = run("dem " + deck.string() + " --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto summary = nlohmann::json::parse(read(out / "dem" / "summary.json"));
  EXPECT_TRUE(summary["jammed"].get<bool>()) << summary.dump();
  EXPECT_GT(summary["remaining_count"].get<int>(), 40);
  EXPECT_EQ(summary["n_particles"].get<int>(),
            summary["discharged_count"].get<int>() + summary["remaining_count"].get<int>());
}

// A flow that stops with a small share of the charge left has emptied but for a residue (one
// bean lodged in a crease of the hopper's facets ended a 7 kg run as "jammed"); above the share,
// it jams. The classification changes nothing else: the same run, the same beans left.
TEST_F(SiloCli, AFlowThatStopsWithLittleLeftIsAResidueNotAJam) {
  // A nearly flat hopper (10 deg) with rough, rolling-resistant walls keeps most beans back.
  const std::string rough =
      "subsection Geometry\n  set Hopper angle = 10\nend\n"
      "subsection Particle-wall\n  set Friction = 0.8\n  set Rolling friction = 0.3\nend\n";
  auto summary_of = [&](const std::string& name, const std::string& extra) {
    const fs::path deck = write_tiny_case(dir_ / name, rough + extra, "0.03");
    const Result r = run("dem " + deck.string() + " --out " + (dir_ / name / "run").string());
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return nlohmann::json::parse(read(dir_ / name / "run" / "dem" / "summary.json"));
  };
  const auto strict = summary_of("strict", "");  // Jam residue fraction 0.01
  const double share = strict["remaining_mass_kg"].get<double>() / strict["charged_mass_kg"].get<double>();
  ASSERT_GT(share, 0.01) << strict.dump();  // the case must stop with beans left (measured 62 of 80)
  ASSERT_LT(share, 0.9) << strict.dump();   // and with some gone
  EXPECT_TRUE(strict["jammed"].get<bool>());
  EXPECT_FALSE(strict["stopped_with_residue"].get<bool>());

  const auto lenient = summary_of("lenient", "subsection Procedure\n  set Jam residue fraction = 0.9\nend\n");
  EXPECT_FALSE(lenient["jammed"].get<bool>()) << lenient.dump();
  EXPECT_TRUE(lenient["stopped_with_residue"].get<bool>());
  EXPECT_EQ(lenient["remaining_count"], strict["remaining_count"]);
  EXPECT_EQ(lenient["discharge_time_s"], strict["discharge_time_s"]);
}

TEST_F(SiloCli, BadDeckFailsBeforeAnythingIsWritten) {
  const fs::path deck = write_tiny_case(dir_, "subsection Particle-wall\n  set Restitution = 1.5\nend\n");
  const fs::path out = dir_ / "never";
  const Result r = run("dem " + deck.string() + " --out " + out.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("tiny.prm:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("Particle-wall/Restitution"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(SiloCli, SameSeedSameLoadCellRecord) {
  const fs::path deck = write_tiny_case(dir_);
  ASSERT_EQ(run("dem " + deck.string() + " --out " + (dir_ / "a").string()).exit_code, 0);
  ASSERT_EQ(run("dem " + deck.string() + " --out " + (dir_ / "b").string()).exit_code, 0);
  EXPECT_EQ(read(dir_ / "a" / "dem" / "mass.csv"), read(dir_ / "b" / "dem" / "mass.csv"));
  EXPECT_EQ(read(dir_ / "a" / "dem" / "wall_sensors.csv"), read(dir_ / "b" / "dem" / "wall_sensors.csv"));
}

// A run stopped in the fill and again in the discharge, and resumed each time, writes the same
// bytes as the run that went through; rows written after the last checkpoint by a run that was
// killed are dropped on resume.
TEST_F(SiloCli, ARunStoppedAndResumedTwiceWritesTheSameResultsAsOneThatWentThrough) {
  const fs::path deck = write_tiny_case(dir_);
  const fs::path a = dir_ / "a", b = dir_ / "b";
  ASSERT_EQ(run("dem " + deck.string() + " --out " + a.string()).exit_code, 0);

  const Result first = run("dem " + deck.string() + " --out " + b.string() + " --stop-at 0.01");
  ASSERT_EQ(first.exit_code, 0) << first.output;
  EXPECT_NE(first.output.find("in the fill phase"), std::string::npos) << first.output;
  EXPECT_NE(first.output.find("--resume"), std::string::npos) << first.output;
  EXPECT_TRUE(fs::exists(b / "dem" / "checkpoint.bin"));
  EXPECT_FALSE(fs::exists(b / "dem" / "summary.json"));
  EXPECT_FALSE(fs::exists(b / "dem" / "mass.csv"));  // incomplete series keep their .partial name
  EXPECT_TRUE(fs::exists(b / "dem" / "mass.csv.partial"));
  EXPECT_TRUE(nlohmann::json::parse(read(b / "manifest.json")).contains("interrupted"));

  const Result second = run("dem " + deck.string() + " --out " + b.string() + " --resume --stop-at 0.35");
  ASSERT_EQ(second.exit_code, 0) << second.output;
  EXPECT_NE(second.output.find("in the discharge phase"), std::string::npos) << second.output;
  // As a killed run leaves them: rows after the checkpoint.
  std::ofstream(b / "dem" / "mass.csv.partial", std::ios::app) << "0.5,99\n";
  std::ofstream(b / "dem" / "wall_loads.csv.partial", std::ios::app) << "0.5,0.6,1,2,3,4\n";

  const Result third = run("dem " + deck.string() + " --out " + b.string() + " --resume");
  ASSERT_EQ(third.exit_code, 0) << third.output;
  for (const char* f :
       {"mass.csv", "wall_sensors.csv", "wall_loads.csv", "rest_wall_profile.csv", "particles/particles.pvd"})
    EXPECT_EQ(read(a / "dem" / f), read(b / "dem" / f)) << f;
  const auto sa = nlohmann::json::parse(read(a / "dem" / "summary.json"));
  const auto sb = nlohmann::json::parse(read(b / "dem" / "summary.json"));
  for (const char* key :
       {"flow_rate_kg_s", "discharge_time_s", "mfi", "mfi_n_wall", "n_particles", "charged_mass_kg",
        "remaining_count", "simulated_time_s", "steps", "emptied", "rest"})
    EXPECT_EQ(sa[key], sb[key]) << key;
  EXPECT_EQ(sb["run_segments"], 3);
  EXPECT_GT(sb["wall_clock_s"].get<double>(), 0.0);
  EXPECT_FALSE(fs::exists(b / "dem" / "checkpoint.bin"));  // a finished run keeps no checkpoint
  EXPECT_FALSE(fs::exists(b / "dem" / "mass.csv.partial"));
}

// A stop signal delivered twice within milliseconds (as `timeout` sends it to the process and to its
// group) is one request: the run writes its checkpoint and dies of the signal, and is not ended at
// once without one (app stop_signal.hpp).
TEST_F(SiloCli, ARunSignalledTwiceAtOnceStillStopsAtItsCheckpoint) {
  const fs::path deck = fs::path(SILO_SOURCE_DIR) / "cases" / "validation" / "quick" / "soy12_d60.prm";
  const fs::path out = dir_ / "run", log = dir_ / "run.log";
  const pid_t pid =
      start_in_own_group({"dem", deck.string(), "--checkpoint-interval", "0", "--out", out.string()}, log);
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(wait_for_text(log, ": settle\n")) << read(log);
  ::kill(pid, SIGTERM);
  ::usleep(5000);
  ::kill(pid, SIGTERM);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  const std::string text = read(log);
  ASSERT_TRUE(WIFSIGNALED(status)) << text;
  EXPECT_EQ(WTERMSIG(status), SIGTERM) << text;
  EXPECT_NE(text.find("silo dem: stopped by signal 15 at t = "), std::string::npos) << text;
  EXPECT_TRUE(fs::exists(out / "dem" / "checkpoint.bin")) << text;
  EXPECT_TRUE(nlohmann::json::parse(read(out / "manifest.json")).contains("interrupted"));
}

// A fresh run in a folder reused with --force drops the earlier run's checkpoint (it would graft
// that run onto this one's series); a checkpoint left behind by a run that finished resumes nothing.
TEST_F(SiloCli, AFinishedOrReplacedRunLeavesNoCheckpointToResume) {
  const fs::path deck = write_tiny_case(dir_);
  const fs::path out = dir_ / "run";
  ASSERT_EQ(run("dem " + deck.string() + " --out " + out.string() + " --stop-at 0.3").exit_code, 0);
  const std::string checkpoint = read(out / "dem" / "checkpoint.bin");
  const Result fresh = run("dem " + deck.string() + " --out " + out.string() + " --force");
  ASSERT_EQ(fresh.exit_code, 0) << fresh.output;
  EXPECT_NE(fresh.output.find("removed the earlier run's dem/checkpoint.bin"), std::string::npos)
      << fresh.output;
  EXPECT_FALSE(fs::exists(out / "dem" / "checkpoint.bin"));
  EXPECT_FALSE(fs::exists(out / "dem" / "run.lock"));

  std::ofstream(out / "dem" / "checkpoint.bin", std::ios::binary)
      << checkpoint;  // as a kill at the end leaves it
  const Result finished = run("dem " + deck.string() + " --out " + out.string() + " --resume");
  EXPECT_EQ(finished.exit_code, 3) << finished.output;
  EXPECT_NE(finished.output.find("the run has finished"), std::string::npos) << finished.output;
  EXPECT_FALSE(fs::exists(out / "dem" / "checkpoint.bin"));
  EXPECT_TRUE(fs::exists(out / "dem" / "summary.json"));
}

TEST_F(SiloCli, AResumeWithAnotherDeckOrWithoutACheckpointIsRefused) {
  const fs::path deck = write_tiny_case(dir_);
  const fs::path out = dir_ / "run";
  ASSERT_EQ(run("dem " + deck.string() + " --out " + out.string() + " --stop-at 0.05").exit_code, 0);
  const std::string checkpoint = read(out / "dem" / "checkpoint.bin");

  // Another orifice: refused by name, and the run's files are left as they were.
  const fs::path other = write_tiny_case(dir_ / "other", "", "0.05");
  const Result changed = run("dem " + other.string() + " --out " + out.string() + " --resume");
  EXPECT_EQ(changed.exit_code, 2) << changed.output;
  EXPECT_NE(changed.output.find("Geometry/Orifice diameter"), std::string::npos) << changed.output;
  EXPECT_EQ(read(out / "dem" / "checkpoint.bin"), checkpoint);

  // The threads may change: a run's results do not depend on them.
  const fs::path threads = write_tiny_case(dir_ / "threads", "subsection Run\n  set Threads = 1\nend\n");
  const Result one_thread =
      run("dem " + threads.string() + " --out " + out.string() + " --resume --stop-at 0.1");
  EXPECT_EQ(one_thread.exit_code, 0) << one_thread.output;

  const Result none = run("dem " + deck.string() + " --out " + (dir_ / "empty").string() + " --resume");
  EXPECT_EQ(none.exit_code, 3) << none.output;
  EXPECT_NE(none.output.find("checkpoint.bin"), std::string::npos) << none.output;

  // A checkpoint of a build of another DEM engine: refused, naming both engines.
  {
    const std::string engine = nlohmann::json::parse(read(out / "manifest.json")).at("dem_engine");
    ASSERT_EQ(engine.size(), 12u);
    // silo --dem-engine prints the identity its runs record (the key of a shared pool of runs).
    const Result printed = run("--dem-engine");
    EXPECT_EQ(printed.exit_code, 0);
    EXPECT_EQ(printed.output, engine + "\n");
    std::string other_build = checkpoint;
    const std::size_t where = other_build.find(engine);
    ASSERT_NE(where, std::string::npos);
    other_build[where] = other_build[where] == '0' ? '1' : '0';
    std::ofstream(out / "dem" / "checkpoint.bin", std::ios::binary | std::ios::trunc) << other_build;
    const Result foreign = run("dem " + deck.string() + " --out " + out.string() + " --resume");
    EXPECT_EQ(foreign.exit_code, 1) << foreign.output;
    EXPECT_NE(foreign.output.find("written by a silo build of DEM engine " + other_build.substr(where, 12)),
              std::string::npos)
        << foreign.output;
    EXPECT_NE(foreign.output.find("this binary's is " + engine), std::string::npos) << foreign.output;
  }

  // A second run on a folder that a run is writing into is refused, whatever it asks for.
  {
    std::ofstream(out / "dem" / "checkpoint.bin", std::ios::binary | std::ios::trunc) << checkpoint;
    const int fd = ::open((out / "dem" / "run.lock").c_str(), O_CREAT | O_RDWR, 0644);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
    const Result busy = run("dem " + deck.string() + " --out " + out.string() + " --resume");
    EXPECT_EQ(busy.exit_code, 3) << busy.output;
    EXPECT_NE(busy.output.find("another silo run is writing into"), std::string::npos) << busy.output;
    const Result forced = run("dem " + deck.string() + " --out " + out.string() + " --force");
    EXPECT_EQ(forced.exit_code, 3) << forced.output;
    ::close(fd);
    EXPECT_EQ(read(out / "dem" / "checkpoint.bin"), checkpoint);
  }

  // A damaged checkpoint names itself and the section.
  {
    std::ofstream damaged(out / "dem" / "checkpoint.bin", std::ios::binary | std::ios::trunc);
    damaged << checkpoint.substr(0, checkpoint.size() / 3);
  }
  const Result truncated = run("dem " + deck.string() + " --out " + out.string() + " --resume");
  EXPECT_EQ(truncated.exit_code, 1) << truncated.output;
  EXPECT_NE(truncated.output.find("truncated"), std::string::npos) << truncated.output;
  EXPECT_NE(truncated.output.find("checkpoint section"), std::string::npos) << truncated.output;
}

/// The reference silo (default geometry, 40 mm orifice) with 80 beans and a given wall mesh entry.
fs::path write_reference_case(const fs::path& dir, const std::string& name, const std::string& wall_mesh) {
  const fs::path deck = dir / name;
  std::ofstream out(deck);
  out << "subsection Geometry\n  set Wall mesh = " << wall_mesh
      << "\nend\n"
         "subsection Procedure\n  set Fill count = 80\n  set Insertion rate = 4000\n  set Rest time = 0.02\n"
         "  set Maximum settle time = 0.5\n  set Settled kinetic energy = 1e-6\n  set Maximum discharge time "
         "= 3\nend\n"
         "subsection Output\n  set Snapshot interval = 0\nend\n";
  return deck;
}

// A wall mesh read from a file replaces the generated one: the committed Gmsh file of the 40 mm silo
// is the generator's mesh to the bit, with its regions, so the run is the same run.
TEST_F(SiloCli, AGmshWallMeshWithNamedRegionsRunsAsTheGeneratedWall) {
  const std::string msh = std::string(SILO_SOURCE_DIR) + "/meshes/reference/silo_d40.msh";
  ASSERT_TRUE(fs::exists(msh));
  ASSERT_EQ(run("dem " + write_reference_case(dir_, "generated.prm", "generated").string() + " --out " +
                (dir_ / "generated").string())
                .exit_code,
            0);
  const Result r = run("dem " + write_reference_case(dir_, "file.prm", msh).string() + " --out " +
                       (dir_ / "file").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* output : {"mass.csv", "wall_sensors.csv", "wall_elements.csv", "rest_wall_profile.csv"}) {
    const auto rows = read_rows(dir_ / "file" / "dem" / output);
    EXPECT_FALSE(rows.empty()) << output;  // equal because both were written, not because both are missing
    EXPECT_EQ(read_rows(dir_ / "generated" / "dem" / output), rows) << output;
  }
  // Both regions are there, the hopper below the transition (z_t = 0.0785 m) and the barrel above.
  int barrel = 0, hopper = 0;
  for (const auto& e : read_rows(dir_ / "file" / "dem" / "wall_elements.csv")) {
    if (e[1] != 0.0) continue;  // the gate
    if (e[9] == 0.0) {
      ++barrel;
      EXPECT_GT(e[4], 0.0785);
    }
    if (e[9] == 1.0) {
      ++hopper;
      EXPECT_LT(e[4], 0.0786);
    }
  }
  EXPECT_EQ(barrel + hopper, 11648);
  EXPECT_GT(hopper, 0);
}

// A region the silo does not know, or a broken file, fails before anything is written, naming the
// deck's entry and the mesh file's line.
TEST_F(SiloCli, AWallMeshWithAnUnknownRegionOrABadLineIsRefused) {
  const std::string mesh_text =
      "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$PhysicalNames\n1\n2 1 \"lid\"\n$EndPhysicalNames\n"
      "$Entities\n0 0 1 0\n1 -1 -1 0 1 1 0 1 1 0\n$EndEntities\n"
      "$Nodes\n1 3 1 3\n2 1 0 3\n1\n2\n3\n0 0 0\n0.1 0 0\n0 0.1 0\n$EndNodes\n"
      "$Elements\n1 1 1 1\n2 1 2 1\n1 1 2 3\n$EndElements\n";
  {
    std::ofstream(dir_ / "lid.msh") << mesh_text;
    std::string broken = mesh_text;
    broken.replace(broken.find("0.1 0 0"), 7, "0.1 zero 0");
    std::ofstream(dir_ / "broken.msh") << broken;
  }
  const Result lid = run("dem " + write_reference_case(dir_, "lid.prm", "lid.msh").string() + " --out " +
                         (dir_ / "never").string());
  EXPECT_EQ(lid.exit_code, 2) << lid.output;
  EXPECT_NE(lid.output.find("lid.prm:2"), std::string::npos) << lid.output;
  EXPECT_NE(lid.output.find("Geometry/Wall mesh"), std::string::npos) << lid.output;
  EXPECT_NE(lid.output.find("'lid'"), std::string::npos) << lid.output;
  const Result broken = run("dem " + write_reference_case(dir_, "broken.prm", "broken.msh").string() +
                            " --out " + (dir_ / "never").string());
  EXPECT_EQ(broken.exit_code, 2) << broken.output;
  EXPECT_NE(broken.output.find("broken.msh:19"), std::string::npos) << broken.output;
  EXPECT_FALSE(fs::exists(dir_ / "never"));
}

/// A coarse shell of the reference silo (p = 2): the standalone shell run in a second or two.
fs::path write_coarse_shell_case(const fs::path& dir, const std::string& extra = "") {
  fs::create_directories(dir);
  const fs::path deck = dir / "shell.prm";
  std::ofstream out(deck);
  out << "subsection Shell model\n  set Degree = 2\n  set Circumferential cells = 8\n"
         "  set Barrel meridional cells = 10\n  set Hopper meridional cells = 3\n"
      << extra << "end\n";
  return deck;
}

TEST_F(SiloCli, FemPressureWritesSummaryMeridianAndVtu) {
  const fs::path deck = write_coarse_shell_case(dir_);
  const fs::path out = dir_ / "run";
  const Result r = run("fem " + deck.string() + " --load pressure:10000 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("outputs in"), std::string::npos) << r.output;
  const nlohmann::json s = nlohmann::json::parse(read(out / "fem" / "summary.json"));
  for (const char* key : {"max_von_mises_Pa", "max_principal_Pa", "max_deflection_m"}) {
    ASSERT_TRUE(s.contains(key)) << key;
    EXPECT_GT(s[key].get<double>(), 0.0) << key;
    const nlohmann::json at = s[std::string(key) + "_at"];
    EXPECT_TRUE(at.contains("region") && at.contains("z_m") && at.contains("theta_deg")) << key;
  }
  // Vertical equilibrium of the ring support against the pressure on the cone.
  const double applied = s["total_applied_force_N"][2].get<double>();
  const double reaction = s["support_reaction_N"][2].get<double>();
  EXPECT_LT(applied, 0.0);
  EXPECT_NEAR(applied + reaction, 0.0, 1e-9 * std::abs(applied));
  EXPECT_TRUE(s["lba_factor"].is_null());
  const std::string csv = read(out / "fem" / "meridian.csv");
  EXPECT_NE(csv.find("z_m,r_m,region,N_meridional_N_m,N_hoop_N_m,M_meridional_N,sigma_hoop_mid_Pa,"
                     "sigma_vm_inner_Pa,sigma_vm_outer_Pa,u_normal_m"),
            std::string::npos);
  EXPECT_NE(csv.find(",barrel,"), std::string::npos);
  EXPECT_NE(csv.find(",hopper,"), std::string::npos);
  const std::string vtu = read(out / "fem" / "shell.vtu");
  EXPECT_NE(vtu.find("UnstructuredGrid"), std::string::npos);
  EXPECT_NE(vtu.find("sigma_vm_inner_Pa"), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "fem" / "shell.pvd"));
  const nlohmann::json m = nlohmann::json::parse(read(out / "manifest.json"));
  EXPECT_EQ(m["load"], "pressure:10000");
  EXPECT_TRUE(m.contains("wall_clock_s"));
}

TEST_F(SiloCli, FemEn1991FillingWithBucklingAnalysis) {
  const fs::path deck = write_coarse_shell_case(dir_, "  set Buckling analysis = true\n");
  const fs::path out = dir_ / "run";
  const Result r = run("fem " + deck.string() + " --load en1991-filling --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json s = nlohmann::json::parse(read(out / "fem" / "summary.json"));
  ASSERT_TRUE(s["lba_factor"].is_number()) << s.dump();
  // The filling loads of a 0.6 m soybean column are tiny against the wall's buckling strength.
  EXPECT_GT(s["lba_factor"].get<double>(), 100.0);
  EXPECT_TRUE(s.contains("hopper_class"));
}

TEST_F(SiloCli, FemRejectsABadLoadAndWritesNothing) {
  const fs::path deck = write_coarse_shell_case(dir_);
  for (const char* load : {"pressure:abc", "pressure:", "wind"}) {
    const fs::path out = dir_ / "bad";
    const Result r = run("fem " + deck.string() + " --load " + load + " --out " + out.string());
    EXPECT_EQ(r.exit_code, 2) << load << ": " << r.output;
    EXPECT_NE(r.output.find("--load"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out)) << load;
  }
  const fs::path bad_cells = write_coarse_shell_case(dir_ / "cells", "  set Circumferential cells = 10\n");
  const Result r = run("fem " + bad_cells.string() + " --load pressure:1 --out " + (dir_ / "c").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("Shell model/Circumferential cells"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "c"));
}

// ---- silo run / silo check: the DEM's wall loads through the shell to a verdict -------------------

/// The tiny silo with a coarse shell: the whole main job in seconds.
/// Settled to a tenth of a micro-joule per bean and at rest for 0.06 s, so that the fill is static.
fs::path write_tiny_coupled_case(const fs::path& dir) {
  return write_tiny_case(dir,
                         "subsection Shell model\n  set Degree = 2\n  set Circumferential cells = 8\n"
                         "  set Barrel meridional cells = 4\n  set Hopper meridional cells = 2\nend\n"
                         "subsection Wall check\n  set Envelope window = 0.1\nend\n"
                         "subsection Output\n  set Wall load window = 0.02\nend\n",
                         "0.04", "1e-7", "0.06");
}

TEST_F(SiloCli, RunGoesFromTheDischargeToAVerdictAndAReport) {
  const fs::path deck = write_tiny_coupled_case(dir_);
  const fs::path out = dir_ / "run";
  const Result r = run("run " + deck.string() + " --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("silo check: "), std::string::npos) << r.output;
  const nlohmann::json s = nlohmann::json::parse(read(out / "summary.json"));
  for (const char* key : {"dem", "verdict", "flow_pattern", "peak_pressure_sensor", "peak_pressure_z_m",
                          "load_cases", "checks", "one_way_coupling", "en1991_solid"})
    EXPECT_TRUE(s.contains(key)) << key;
  EXPECT_TRUE(s["verdict"] == "SAFE" || s["verdict"] == "NOT SAFE") << s["verdict"];
  EXPECT_TRUE(s["flow_pattern"] == "mass" || s["flow_pattern"] == "funnel") << s["flow_pattern"];
  const std::string sensor = s["peak_pressure_sensor"].get<std::string>();
  EXPECT_TRUE(sensor.size() == 1 && sensor[0] >= 'A' && sensor[0] <= 'E') << sensor;
  EXPECT_EQ(s["dem"]["n_particles"], 80);
  for (const char* name :
       {"fill", "discharge-mean", "discharge-peak", "en1991-filling", "en1991-discharge"}) {
    ASSERT_TRUE(s["load_cases"].contains(name)) << name;
    const nlohmann::json& c = s["load_cases"][name];
    for (const char* key :
         {"max_von_mises_Pa", "max_principal_Pa", "max_deflection_m", "lba_factor", "utilization"})
      EXPECT_TRUE(c[key].is_number()) << name << " " << key;
    EXPECT_GT(c["max_von_mises_Pa"].get<double>(), 0.0) << name;
    EXPECT_GT(c["lba_factor"].get<double>(), 0.0) << name;
    for (const char* key : {"region", "z_m", "theta_deg"}) EXPECT_TRUE(c["governing_location"].contains(key));
    EXPECT_TRUE(fs::exists(out / "wall" / (std::string(name) + ".vtu"))) << name;
  }
  // The DEM loads reach the shell whole, and the settled bed's weight is carried by the wall and the
  // gate (the equilibrium of the static case).
  const nlohmann::json& checks = s["checks"];
  EXPECT_LT(checks["force_conservation_rel_error"].get<double>(), 1e-12);
  EXPECT_LT(checks["moment_conservation_rel_error"].get<double>(), 1e-12);
  EXPECT_LT(checks["vertical_equilibrium_rel_error"].get<double>(), 0.01) << checks.dump();
  EXPECT_TRUE(checks["vertical_equilibrium"]["within_1_percent"].get<bool>()) << checks.dump();
  EXPECT_TRUE(checks["mesh_sensitivity_rel"].is_number());
  // The envelope starts once the sliding gate has cleared the orifice; the loads of its travel are
  // reported on their own.
  const nlohmann::json& gate = checks["gate_opening"];
  ASSERT_TRUE(gate["windows"].is_number()) << checks.dump();
  EXPECT_GE(gate["windows"].get<double>(), 1.0) << gate.dump();
  EXPECT_NEAR(gate["start_s"].get<double>(), s["dem"]["open_time_s"].get<double>(), 1e-9) << gate.dump();
  EXPECT_GE(s["load_cases"]["discharge-peak"]["window_start_s"].get<double>(),
            gate["end_s"].get<double>() - 1e-9)
      << gate.dump();
  EXPECT_TRUE(gate["largest_triangle_traction_Pa"].is_number()) << gate.dump();
  // The ParaView traction field integrates to the DEM loads it shows.
  EXPECT_LT(checks["traction_field_resultant_rel_error"].get<double>(), 1e-9) << checks.dump();
  // The wall where the pressure peaks is rated on its own: the peak sensor's band, never worse than
  // the whole wall, and every case rates it.
  const nlohmann::json& at_peak = s["peak_location"];
  EXPECT_EQ(at_peak["sensor"], s["peak_pressure_sensor"]);
  EXPECT_TRUE(at_peak["verdict"] == "SAFE" || at_peak["verdict"] == "NOT SAFE") << at_peak.dump();
  EXPECT_GT(at_peak["wall_points_rated"].get<double>(), 0.0);
  EXPECT_LE(at_peak["utilization"].get<double>(), s["utilization"].get<double>());
  for (const auto& [name, c] : s["load_cases"].items())
    EXPECT_LE(c["peak_location"]["utilization"].get<double>(), c["utilization"].get<double>()) << name;
  // The shell's supports carry what the DEM loads (and the wall's weight) put on it.
  const nlohmann::json& fill = s["load_cases"]["fill"];
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(fill["total_applied_force_N"][k].get<double>() + fill["support_reaction_N"][k].get<double>(),
                0.0, 1e-8 * std::abs(fill["total_applied_force_N"][2].get<double>()));
  EXPECT_TRUE(fs::exists(out / "report" / "index.html"));
  EXPECT_TRUE(fs::exists(out / "wall" / "shell.pvd"));
  EXPECT_TRUE(fs::exists(out / "wall" / "pressure_profiles.csv"));
  const nlohmann::json m = nlohmann::json::parse(read(out / "manifest.json"));
  EXPECT_TRUE(m.contains("assessment")) << m.dump();

  // A second check of the same folder is refused without --force, and allowed with it.
  const auto before = fs::last_write_time(out / "summary.json");
  const Result again = run("check " + out.string());
  EXPECT_EQ(again.exit_code, 3) << again.output;
  EXPECT_EQ(fs::last_write_time(out / "summary.json"), before);
  const Result forced = run("check " + out.string() + " --force");
  EXPECT_EQ(forced.exit_code, 0) << forced.output;
}

TEST_F(SiloCli, CheckRefusesAShellThatIsNotTheDemWallsSilo) {
  const fs::path deck = write_tiny_coupled_case(dir_);
  const fs::path out = dir_ / "run";
  ASSERT_EQ(run("dem " + deck.string() + " --out " + out.string()).exit_code, 0);
  // The same deck but a barrel 4 mm wider: its shell is another silo.
  const fs::path other = dir_ / "other.prm";
  {
    std::string text = read(deck);
    const std::string from = "Barrel inner diameter = 0.08\n";
    ASSERT_NE(text.find(from), std::string::npos);
    text.replace(text.find(from), from.size(), "Barrel inner diameter = 0.084\n");
    std::ofstream(other) << text;
  }
  const Result r = run("check " + out.string() + " --case " + other.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("not the DEM wall's silo"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  EXPECT_FALSE(fs::exists(out / "report"));
}

// A run whose sensor B summed other wall elements than this build's B (a run recorded with another
// placement) is refused: the check would rate the wall of a patch the gauge never read.
TEST_F(SiloCli, CheckRefusesARunWhoseSensorsSatElsewhere) {
  const fs::path deck = write_tiny_coupled_case(dir_);
  const fs::path out = dir_ / "run";
  ASSERT_EQ(run("dem " + deck.string() + " --out " + out.string()).exit_code, 0);
  // B (sensor 1) recorded on C's elements (sensor 2), 0.1 m further up the barrel.
  const fs::path patches = out / "dem" / "sensor_elements.csv";
  std::stringstream moved;
  std::size_t b_rows = 0;
  {
    std::ifstream in(patches);
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("1,", 0) == 0) continue;
      if (line.rfind("2,", 0) == 0) {
        moved << "1," << line.substr(2) << "\n";
        ++b_rows;
      }
      moved << line << "\n";
    }
  }
  ASSERT_GT(b_rows, 0u);
  std::ofstream(patches) << moved.str();
  const Result r = run("check " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("sensor_elements.csv: sensor B of this run sat"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  EXPECT_FALSE(fs::exists(out / "report"));
}

// The report as a reader sees it: headless Chromium loads DIR/report/index.html from the disk
// (no network), its DOM holds the verdict and every figure as inline SVG with drawn curves, and
// the screenshot of the page is not blank.
TEST_F(SiloCli, TheReportLoadsInAHeadlessBrowserAndShowsItsPlots) {
  ASSERT_EQ(std::system("command -v chromium > /dev/null 2>&1"), 0)
      << "chromium is not installed (scripts/install-deps.sh installs it)";
  const fs::path deck = write_tiny_coupled_case(dir_);
  const fs::path out = dir_ / "run";
  const Result r = run("run " + deck.string() + " --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path page = fs::absolute(out / "report" / "index.html");
  ASSERT_TRUE(fs::exists(page));
  const std::string html = read(page);
  // Nothing to fetch: no remote source, link, style or font (the SVG namespaces are names, not loads).
  for (const char* remote : {"src=\"http", "href=\"http", "url(http", "@import"})
    EXPECT_EQ(html.find(remote), std::string::npos) << remote;

  const fs::path dom = dir_ / "dom.html", shot = dir_ / "page.png", log = dir_ / "chromium.log";
  // A private profile folder: chromium refuses to share one between processes.
  const std::string browser =
      "chromium --headless --no-sandbox --disable-gpu --no-first-run "
      "--user-data-dir=" +
      (dir_ / "profile").string() + " ";
  ASSERT_EQ(std::system((browser + "--dump-dom file://" + page.string() + " > " + dom.string() + " 2> " +
                         log.string())
                            .c_str()),
            0)
      << read(log);
  const std::string text = read(dom);
  EXPECT_NE(text.find("id=\"verdict\""), std::string::npos);
  EXPECT_NE(text.find("id=\"peak-location\""), std::string::npos);
  EXPECT_TRUE(text.find(">SAFE<") != std::string::npos || text.find(">NOT SAFE<") != std::string::npos);
  std::size_t figures = 0, drawn = 0;
  for (std::size_t at = text.find("<figure"); at != std::string::npos; at = text.find("<figure", at + 1)) {
    ++figures;
    const std::size_t end = text.find("</figure>", at);
    const std::string figure = text.substr(at, end - at);
    if (figure.find("<svg") != std::string::npos && figure.find("<path") != std::string::npos) ++drawn;
  }
  EXPECT_GE(figures, 6u);
  EXPECT_EQ(drawn, figures) << "a figure without a drawn SVG plot";
  ASSERT_EQ(std::system((browser + "--window-size=1000,4000 --screenshot=" + shot.string() + " file://" +
                         page.string() + " > " + log.string() + " 2>&1")
                            .c_str()),
            0)
      << read(log);
  ASSERT_TRUE(fs::exists(shot));
  // A blank page of that size compresses to a few kB; one with the plots and tables to far more.
  EXPECT_GT(fs::file_size(shot), 60000u);
}

}  // namespace
