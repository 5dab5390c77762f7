// `silo conceal` and `silo diagnose` as a user runs them, on the quick 200-bean case (a few
// seconds a run): the diagnosis is run blind on recordings the DEM wrote with an effect concealed,
// and its verdict compared with the truth only afterwards. The reduced-case proof, with all the
// catalogue and more effects, is results/diagnosis/ (bench/diagnosis-campaign).
#include "cli_support.hpp"

#include <nlohmann/json.hpp>

#include <cmath>

namespace {

using namespace silo_cli_test;

const std::string quick_case = std::string(SILO_SOURCE_DIR) + "/cases/validation/quick/soy12_d40.prm";

nlohmann::json read_json(const fs::path& p) { return nlohmann::json::parse(read(p)); }

class Diagnose : public SiloCli {
protected:
  /// A recording of the quick case with `effects` concealed (another packing seed, 0.8 of the
  /// time step, the rig's instrument noise).
  fs::path conceal(const std::string& name, const std::string& effects) {
    const fs::path recording = dir_ / name;
    const Result r = run("conceal " + quick_case + " --out " + recording.string() + " " + effects);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return recording;
  }
  Result diagnose(const fs::path& recording, const fs::path& out, const std::string& extra = "") {
    return run("diagnose --recording " + recording.string() + " --out " + out.string() + " " + extra);
  }
};

TEST_F(Diagnose, NoConcealedEffectNamesNoMissingPhysics) {
  const fs::path recording = conceal("none", "");
  ASSERT_TRUE(fs::exists(recording / "load_cell.csv"));
  ASSERT_TRUE(fs::exists(recording / "wall_pressure.csv"));
  const fs::path out = dir_ / "diagnosis";
  const Result r = diagnose(recording, out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = read_json(out / "diagnosis.json");
  EXPECT_EQ(j["verdict"], "no-missing-physics") << j.dump(2);
  EXPECT_TRUE(j["accepted"].empty());
  // The fields the issue names, and every mismatch carrying its numbers.
  for (const char* key :
       {"mismatches", "candidates", "accepted", "recalibrate", "misfit_before", "misfit_after"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_TRUE(j["rivals"].empty());  // nothing named, so nothing as good as it
  EXPECT_FALSE(j.contains("ambiguity"));
  ASSERT_FALSE(j["mismatches"].empty());
  for (const auto& m : j["mismatches"])
    for (const char* key : {"channel", "window", "measured", "simulated", "z"})
      EXPECT_TRUE(m.contains(key)) << key;
  EXPECT_TRUE(fs::exists(out / "report" / "index.html"));
  EXPECT_TRUE(fs::exists(out / "mismatches.csv"));
}

TEST_F(Diagnose, ConcealedLoadCellFallIsBlamedOnTheInstrument) {
  // The stream falls 0.1 m onto the box: the cell reads 0.14 s late and, while the stream hits it,
  // high. (The quick case empties in 0.34 s: a drop of much more delays the whole discharge past
  // the start-up window, whose rate is then nil at any height, and the height is not resolved;
  // the reduced case of results/diagnosis/ takes 0.3 m.)
  const fs::path recording = conceal("load_cell", "--effect load_cell=0.1");
  const nlohmann::json truth = read_json(dir_ / "load_cell.truth.json");
  ASSERT_EQ(truth["effects"][0]["name"], "load_cell");
  const fs::path out = dir_ / "diagnosis";
  // Weighed against a re-tuning (density), not the whole catalogue, to keep the test short.
  const Result r = diagnose(recording, out, "--candidates load_cell,density");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = read_json(out / "diagnosis.json");
  EXPECT_EQ(j["verdict"], "missing-physics") << j.dump(2);
  ASSERT_FALSE(j["accepted"].empty()) << j.dump(2);
  EXPECT_EQ(j["accepted"][0]["name"], "load_cell");
  const auto& drop = j["accepted"][0]["parameters"].begin().value();
  EXPECT_NEAR(drop["value"].get<double>(), 0.1, 0.05) << j.dump(2);
  EXPECT_LE(drop["interval"][0].get<double>(), 0.1) << j.dump(2);  // the truth in the 95 % interval
  EXPECT_GE(drop["interval"][1].get<double>(), 0.1) << j.dump(2);
  EXPECT_LT(j["misfit_after"].get<double>(), 0.5 * j["misfit_before"].get<double>());
  // The ranking carries a score for each candidate weighed.
  ASSERT_FALSE(j["candidates"].empty());
  for (const auto& c : j["candidates"]) {
    EXPECT_TRUE(c.contains("name"));
    EXPECT_TRUE(c.contains("score"));
  }

  // Given the same OUT again, the diagnosis keeps its finished runs (same DEM engine and deck) and
  // resumes a stopped one from its checkpoint: here the baseline's first seed, stopped by hand
  // 0.2 s into its fill from the deck its manifest recorded. The verdict and the fit come out the
  // same, since a resumed run is bitwise the one that went through.
  const fs::path seed1 = out / "runs" / "baseline" / "seed1";
  const nlohmann::json manifest = read_json(seed1 / "manifest.json");
  const fs::path deck = dir_ / "seed1.prm";
  {
    std::ofstream prm(deck);
    for (const auto& [subsection, entries] : manifest["parameters"].items()) {
      prm << "subsection " << subsection << "\n";
      for (const auto& [entry, value] : entries.items())
        prm << "  set " << entry << " = " << value.get<std::string>() << "\n";
      prm << "end\n";
    }
  }
  const Result stopped = run("dem " + deck.string() + " --out " + seed1.string() + " --force --stop-at 0.2");
  ASSERT_EQ(stopped.exit_code, 0) << stopped.output;
  ASSERT_TRUE(fs::exists(seed1 / "dem" / "checkpoint.bin"));
  ASSERT_FALSE(fs::exists(seed1 / "dem" / "summary.json"));
  const Result again = diagnose(recording, out, "--candidates load_cell,density --force");
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("baseline seed 1 (resumed from its checkpoint)"), std::string::npos)
      << again.output;
  EXPECT_NE(again.output.find("run baseline seed 2: kept (same DEM engine and deck)"), std::string::npos)
      << again.output;
  const nlohmann::json k = read_json(out / "diagnosis.json");
  EXPECT_EQ(k["verdict"], j["verdict"]);
  EXPECT_EQ(k["misfit_before"], j["misfit_before"]);
  EXPECT_EQ(k["accepted"], j["accepted"]);
}

TEST_F(Diagnose, TwoRecordingsOfOneRigAreWeighedTogether) {
  // The same concealed fall at two orifices: one drop height explains both, fitted on the features
  // of both (keyed by recording), each recording's runs in its own folder.
  const std::string d60 = std::string(SILO_SOURCE_DIR) + "/cases/validation/quick/soy12_d60.prm";
  const fs::path a = conceal("d40", "--effect load_cell=0.1");
  const fs::path b = dir_ / "d60";
  const Result cb = run("conceal " + d60 + " --out " + b.string() + " --effect load_cell=0.1");
  ASSERT_EQ(cb.exit_code, 0) << cb.output;
  const fs::path out = dir_ / "both";
  const Result r = run("diagnose --recording " + a.string() + " --recording " + b.string() + " --out " +
                       out.string() + " --candidates load_cell,density");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = read_json(out / "diagnosis.json");
  ASSERT_EQ(j["conditions"].size(), 2u) << j.dump(2);
  EXPECT_EQ(j["conditions"][0]["name"], "d40");
  EXPECT_EQ(j["conditions"][1]["name"], "d60");
  EXPECT_TRUE(fs::exists(out / "runs" / "d40" / "baseline" / "seed1" / "dem" / "summary.json"));
  EXPECT_TRUE(fs::exists(out / "runs" / "d60" / "baseline" / "seed1" / "dem" / "summary.json"));
  bool seen[2] = {false, false};
  for (const auto& m : j["mismatches"]) {
    seen[0] = seen[0] || m["condition"] == "d40";
    seen[1] = seen[1] || m["condition"] == "d60";
  }
  EXPECT_TRUE(seen[0] && seen[1]) << j.dump(2);
  EXPECT_EQ(j["verdict"], "missing-physics") << j.dump(2);
  ASSERT_FALSE(j["accepted"].empty()) << j.dump(2);
  EXPECT_EQ(j["accepted"][0]["name"], "load_cell");
  const auto& drop = j["accepted"][0]["parameters"].begin().value();
  EXPECT_LE(drop["interval"][0].get<double>(), 0.1) << j.dump(2);
  EXPECT_GE(drop["interval"][1].get<double>(), 0.1) << j.dump(2);

  // One deck for two recordings is ambiguous: refused before anything is written.
  const Result ambiguous = run("diagnose --recording " + a.string() + " --recording " + b.string() +
                               " --case " + quick_case + " --out " + (dir_ / "x").string());
  EXPECT_EQ(ambiguous.exit_code, 2) << ambiguous.output;
  EXPECT_NE(ambiguous.output.find("one --case for each --recording"), std::string::npos) << ambiguous.output;
  EXPECT_FALSE(fs::exists(dir_ / "x"));
}

TEST_F(Diagnose, MalformedRecordingIsRefusedWithFileLineAndColumn) {
  const fs::path recording = dir_ / "bad";
  fs::create_directories(recording);
  fs::copy_file(quick_case, recording / "case.prm");
  {
    std::ofstream f(recording / "load_cell.csv");
    f << "time_s,mass_kg\n0,0\n0.01,0.001\n0.005,0.002\n";  // time goes backwards on line 4
  }
  const fs::path out = dir_ / "diagnosis";
  const Result r = diagnose(recording, out);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("load_cell.csv"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("line 4"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("column 1"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out)) << "nothing is written for a bad recording";
}

TEST_F(Diagnose, UnknownCandidateAndUnknownEffectAreRefused) {
  const fs::path recording = dir_ / "rec";
  fs::create_directories(recording);
  fs::copy_file(quick_case, recording / "case.prm");
  const Result r = diagnose(recording, dir_ / "out", "--candidates cohesion,magnetism");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("magnetism"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
  const Result c = run("conceal " + quick_case + " --out " + (dir_ / "c").string() + " --effect magnetism=1");
  EXPECT_EQ(c.exit_code, 2) << c.output;
  EXPECT_NE(c.output.find("magnetism"), std::string::npos) << c.output;
  EXPECT_FALSE(fs::exists(dir_ / "c"));
}

}  // namespace
