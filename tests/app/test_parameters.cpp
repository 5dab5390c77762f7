// The input deck: every kind of bad input becomes an InputError naming file, line and entry; the
// reference deck, the template and the embedded default parse to what they document.
#include "silo/app/embedded_default_case.hpp"
#include "silo/app/parameters.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

namespace fs = std::filesystem;
using silo::app::CaseParameters;
using silo::app::InputError;
using silo::app::parse_case_file;
using silo::app::parse_case_text;

namespace {

class DeckTest : public ::testing::Test {
protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("silo_test_parameters_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }

  std::string write(const std::string& name, const std::string& text) const {
    const fs::path path = dir_ / name;
    std::ofstream out(path, std::ios::binary);
    out << text;
    return path.string();
  }

  /// Writes `text` as case.prm, parses it and checks the error's file, line and entry and that
  /// what() carries them in the "FILE:LINE: entry 'E': ..." form. Returns the error.
  std::optional<InputError> expect_error(const std::string& text, unsigned int line,
                                         const std::string& entry) const {
    const std::string path = write("case.prm", text);
    try {
      parse_case_file(path);
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), path);
      EXPECT_EQ(e.line(), line);
      EXPECT_EQ(e.entry(), entry);
      std::string prefix = path;
      if (line > 0) prefix += ":" + std::to_string(line);
      prefix += ": ";
      if (!entry.empty()) prefix += "entry '" + entry + "': ";
      EXPECT_EQ(std::string(e.what()).rfind(prefix, 0), 0U) << e.what();
      return e;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not an InputError: " << e.what();
      return std::nullopt;
    }
    ADD_FAILURE() << "the deck was accepted:\n" << text;
    return std::nullopt;
  }

  static bool contains(const std::optional<InputError>& e, const std::string& part) {
    return e && std::string(e->what()).find(part) != std::string::npos;
  }

  fs::path dir_;
};

const std::string kReferenceDeck = std::string(SILO_SOURCE_DIR) + "/cases/reference/soy12_d40_reduced.prm";

void expect_same(const CaseParameters& a, const CaseParameters& b) {
  EXPECT_EQ(a.run.seed, b.run.seed);
  EXPECT_EQ(a.run.threads, b.run.threads);
  EXPECT_DOUBLE_EQ(a.run.progress_interval_s, b.run.progress_interval_s);

  EXPECT_DOUBLE_EQ(a.geometry.barrel_inner_diameter_m, b.geometry.barrel_inner_diameter_m);
  EXPECT_DOUBLE_EQ(a.geometry.barrel_height_m, b.geometry.barrel_height_m);
  EXPECT_DOUBLE_EQ(a.geometry.hopper_angle_deg, b.geometry.hopper_angle_deg);
  EXPECT_EQ(a.geometry.hopper_angle_convention, b.geometry.hopper_angle_convention);
  EXPECT_DOUBLE_EQ(a.geometry.orifice_diameter_m, b.geometry.orifice_diameter_m);
  EXPECT_DOUBLE_EQ(a.geometry.barrel_wall_thickness_m, b.geometry.barrel_wall_thickness_m);
  EXPECT_DOUBLE_EQ(a.geometry.hopper_wall_thickness_m, b.geometry.hopper_wall_thickness_m);
  EXPECT_EQ(a.geometry.wall_mesh, b.geometry.wall_mesh);
  EXPECT_DOUBLE_EQ(a.geometry.wall_mesh_length_unit_m, b.geometry.wall_mesh_length_unit_m);
  EXPECT_EQ(a.geometry.circumferential_segments, b.geometry.circumferential_segments);

  EXPECT_DOUBLE_EQ(a.bean.moisture_content_pct, b.bean.moisture_content_pct);
  EXPECT_EQ(a.bean.shape, b.bean.shape);
  EXPECT_DOUBLE_EQ(a.bean.diameter_m, b.bean.diameter_m);
  EXPECT_DOUBLE_EQ(a.bean.length_m, b.bean.length_m);
  EXPECT_DOUBLE_EQ(a.bean.width_m, b.bean.width_m);
  EXPECT_DOUBLE_EQ(a.bean.thickness_m, b.bean.thickness_m);
  EXPECT_DOUBLE_EQ(a.bean.density_kg_m3, b.bean.density_kg_m3);
  EXPECT_DOUBLE_EQ(a.bean.youngs_modulus_Pa, b.bean.youngs_modulus_Pa);
  EXPECT_DOUBLE_EQ(a.bean.poisson_ratio, b.bean.poisson_ratio);

  EXPECT_DOUBLE_EQ(a.wall_material.density_kg_m3, b.wall_material.density_kg_m3);
  EXPECT_DOUBLE_EQ(a.wall_material.youngs_modulus_Pa, b.wall_material.youngs_modulus_Pa);
  EXPECT_DOUBLE_EQ(a.wall_material.poisson_ratio, b.wall_material.poisson_ratio);

  for (const auto& [x, y] :
       {std::pair(a.particle_particle, b.particle_particle), std::pair(a.particle_wall, b.particle_wall)}) {
    EXPECT_DOUBLE_EQ(x.restitution, y.restitution);
    EXPECT_DOUBLE_EQ(x.friction, y.friction);
    EXPECT_DOUBLE_EQ(x.rolling_friction, y.rolling_friction);
  }

  EXPECT_EQ(a.contact_model.normal_tangential_law, b.contact_model.normal_tangential_law);
  EXPECT_EQ(a.contact_model.rolling_resistance, b.contact_model.rolling_resistance);
  EXPECT_DOUBLE_EQ(a.contact_model.rolling_damping_ratio, b.contact_model.rolling_damping_ratio);

  EXPECT_DOUBLE_EQ(a.integration.time_step_s, b.integration.time_step_s);
  EXPECT_DOUBLE_EQ(a.integration.reduced_youngs_modulus_Pa, b.integration.reduced_youngs_modulus_Pa);
  EXPECT_DOUBLE_EQ(a.integration.gravity_m_s2, b.integration.gravity_m_s2);
  EXPECT_DOUBLE_EQ(a.integration.skin_fraction, b.integration.skin_fraction);

  EXPECT_DOUBLE_EQ(a.procedure.fill_mass_kg, b.procedure.fill_mass_kg);
  EXPECT_EQ(a.procedure.fill_count, b.procedure.fill_count);
  EXPECT_DOUBLE_EQ(a.procedure.insertion_rate_per_s, b.procedure.insertion_rate_per_s);
  EXPECT_DOUBLE_EQ(a.procedure.settle_kinetic_energy_J, b.procedure.settle_kinetic_energy_J);
  EXPECT_DOUBLE_EQ(a.procedure.max_settle_time_s, b.procedure.max_settle_time_s);
  EXPECT_DOUBLE_EQ(a.procedure.rest_time_s, b.procedure.rest_time_s);
  EXPECT_EQ(a.procedure.gate, b.procedure.gate);
  EXPECT_DOUBLE_EQ(a.procedure.gate_speed_m_s, b.procedure.gate_speed_m_s);
  EXPECT_DOUBLE_EQ(a.procedure.max_discharge_time_s, b.procedure.max_discharge_time_s);
  EXPECT_DOUBLE_EQ(a.procedure.jam_time_s, b.procedure.jam_time_s);
  EXPECT_DOUBLE_EQ(a.procedure.empty_fraction, b.procedure.empty_fraction);

  EXPECT_DOUBLE_EQ(a.output.sensor_interval_s, b.output.sensor_interval_s);
  EXPECT_DOUBLE_EQ(a.output.wall_load_window_s, b.output.wall_load_window_s);

  EXPECT_EQ(a.shell_model.degree, b.shell_model.degree);
  EXPECT_EQ(a.shell_model.circumferential_cells, b.shell_model.circumferential_cells);
  EXPECT_EQ(a.shell_model.barrel_meridional_cells, b.shell_model.barrel_meridional_cells);
  EXPECT_EQ(a.shell_model.hopper_meridional_cells, b.shell_model.hopper_meridional_cells);
  EXPECT_EQ(a.shell_model.global_refinements, b.shell_model.global_refinements);
  EXPECT_EQ(a.shell_model.support, b.shell_model.support);
  EXPECT_EQ(a.shell_model.self_weight, b.shell_model.self_weight);
  EXPECT_EQ(a.shell_model.buckling_analysis, b.shell_model.buckling_analysis);

  EXPECT_DOUBLE_EQ(a.silo_loads.bulk_unit_weight_N_m3, b.silo_loads.bulk_unit_weight_N_m3);
  EXPECT_DOUBLE_EQ(a.silo_loads.lateral_pressure_ratio, b.silo_loads.lateral_pressure_ratio);
  EXPECT_DOUBLE_EQ(a.silo_loads.wall_friction_barrel, b.silo_loads.wall_friction_barrel);
  EXPECT_DOUBLE_EQ(a.silo_loads.wall_friction_hopper, b.silo_loads.wall_friction_hopper);
  EXPECT_DOUBLE_EQ(a.silo_loads.internal_friction_angle_deg, b.silo_loads.internal_friction_angle_deg);
  EXPECT_DOUBLE_EQ(a.silo_loads.discharge_factor_C_h, b.silo_loads.discharge_factor_C_h);
  EXPECT_DOUBLE_EQ(a.silo_loads.discharge_factor_C_w, b.silo_loads.discharge_factor_C_w);
  EXPECT_DOUBLE_EQ(a.silo_loads.bottom_load_factor_C_b, b.silo_loads.bottom_load_factor_C_b);

  EXPECT_DOUBLE_EQ(a.output.snapshot_interval_s, b.output.snapshot_interval_s);
  EXPECT_DOUBLE_EQ(a.output.load_cell_interval_s, b.output.load_cell_interval_s);
}

// ---------------------------------------------------------------------------------------------
// Bad input, one kind per test
// ---------------------------------------------------------------------------------------------

TEST_F(DeckTest, UnknownEntryNamesLineAndEntry) {
  const auto e = expect_error(
      "# a deck\n"
      "subsection Bean\n"
      "  set Diameter = 0.008\n"
      "  set Diamter  = 0.008\n"
      "end\n",
      4, "Bean/Diamter");
  EXPECT_TRUE(contains(e, "unknown entry 'Diamter'")) << (e ? e->what() : "");
  EXPECT_TRUE(contains(e, "did you mean 'Diameter'?"));
}

TEST_F(DeckTest, UnknownSubsectionNamesLineAndSubsection) {
  const auto e = expect_error(
      "subsection Geometry\n"
      "  set Orifice diameter = 0.05\n"
      "end\n"
      "\n"
      "subsection Beans\n"
      "  set Diameter = 0.008\n"
      "end\n",
      5, "Beans");
  EXPECT_TRUE(contains(e, "unknown subsection 'Beans'"));
  EXPECT_TRUE(contains(e, "did you mean 'Bean'?"));
}

TEST_F(DeckTest, MalformedNumberIsRejected) {
  const auto e = expect_error(
      "subsection Geometry\n"
      "  set Orifice diameter = abc\n"
      "end\n",
      2, "Geometry/Orifice diameter");
  EXPECT_TRUE(contains(e, "value 'abc' is not a Double in [0, 10] (m)")) << (e ? e->what() : "");
}

TEST_F(DeckTest, NegativeDiameterFailsItsPattern) {
  const auto e = expect_error(
      "subsection Bean\n"
      "  # below zero\n"
      "  set Diameter = -0.008\n"
      "end\n",
      3, "Bean/Diameter");
  EXPECT_TRUE(contains(e, "value '-0.008' is not a Double in [0, 1] (m)")) << (e ? e->what() : "");
}

TEST_F(DeckTest, RestitutionZeroIsRejected) {
  const auto e = expect_error(
      "subsection Particle-particle\n"
      "  set Friction    = 0.3\n"
      "  set Restitution = 0\n"
      "end\n",
      3, "Particle-particle/Restitution");
  EXPECT_TRUE(contains(e, "(0, 1]"));
}

TEST_F(DeckTest, RestitutionAboveOneIsRejected) {
  const auto e = expect_error(
      "subsection Particle-wall\n"
      "  set Restitution = 1.2\n"
      "end\n",
      2, "Particle-wall/Restitution");
  EXPECT_TRUE(contains(e, "'1.2'"));
}

TEST_F(DeckTest, PoissonHalfIsRejected) {
  const auto e = expect_error(
      "subsection Wall material\n"
      "  set Density         = 1190\n"
      "  set Poisson's ratio = 0.5\n"
      "end\n",
      3, "Wall material/Poisson's ratio");
  EXPECT_TRUE(contains(e, "strictly between -1 and 0.5"));
}

TEST_F(DeckTest, OrificeWiderThanBarrelIsRejected) {
  const auto e = expect_error(
      "subsection Geometry\n"
      "  set Barrel inner diameter = 0.150\n"
      "  set Orifice diameter      = 0.200\n"
      "end\n",
      3, "Geometry/Orifice diameter");
  EXPECT_TRUE(contains(e, "'Geometry/Barrel inner diameter' = '0.150' (line 2)")) << (e ? e->what() : "");
}

TEST_F(DeckTest, PairCheckPointsAtTheLineTheDeckSet) {
  // A barrel narrower than the default orifice: the line to blame is the barrel's.
  const auto e = expect_error(
      "subsection Geometry\n"
      "  set Barrel inner diameter = 0.030\n"
      "end\n",
      2, "Geometry/Barrel inner diameter");
  EXPECT_TRUE(contains(e, "'Geometry/Orifice diameter' = '0.04' (default)")) << (e ? e->what() : "");
}

TEST_F(DeckTest, ClumpWiderThanLongIsRejected) {
  const auto e = expect_error(
      "subsection Bean\n"
      "  set Shape     = clump\n"
      "  set Length    = 0.0082\n"
      "  set Width     = 0.0090\n"
      "  set Thickness = 0.0079\n"
      "end\n",
      4, "Bean/Width");
  EXPECT_TRUE(contains(e, "'Bean/Length' = '0.0082' (line 3)")) << (e ? e->what() : "");
}

TEST_F(DeckTest, MissingWallMeshFileIsRejected) {
  const auto e = expect_error(
      "subsection Geometry\n"
      "  set Wall mesh             = walls_mm.stl\n"
      "  set Wall mesh length unit = 0.001\n"
      "end\n",
      2, "Geometry/Wall mesh");
  EXPECT_TRUE(contains(e, "file 'walls_mm.stl' does not exist")) << (e ? e->what() : "");
}

TEST_F(DeckTest, WallMeshIsFoundNextToTheDeck) {
  write("walls_mm.stl",
        "solid walls\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 10 0 0\nvertex 0 10 0\n"
        "endloop\nendfacet\nendsolid walls\n");
  write("empty.stl", "solid walls\nendsolid walls\n");
  const auto empty =
      expect_error("subsection Geometry\n  set Wall mesh = empty.stl\nend\n", 2, "Geometry/Wall mesh");
  EXPECT_TRUE(contains(empty, "holds no triangles")) << (empty ? empty->what() : "");
  const std::string path = write("case.prm",
                                 "subsection Geometry\n"
                                 "  set Wall mesh = walls_mm.stl\n"
                                 "end\n");
  const CaseParameters c = parse_case_file(path);
  EXPECT_EQ(fs::path(c.geometry.wall_mesh), (dir_ / "walls_mm.stl").lexically_normal());
  EXPECT_EQ(c.as_parsed.at("Geometry").at("Wall mesh"), "walls_mm.stl");
}

TEST_F(DeckTest, ReducedModulusAboveMeasuredIsRejected) {
  const auto e = expect_error(
      "subsection Integration\n"
      "  set Time step               = 2e-5\n"
      "  set Reduced Young's modulus = 5e9\n"
      "end\n",
      3, "Integration/Reduced Young's modulus");
  EXPECT_TRUE(contains(e, "'Bean/Young's modulus' = '2.9329e+09' (default)")) << (e ? e->what() : "");
}

TEST_F(DeckTest, MissingDeckFileIsRejected) {
  const std::string path = (dir_ / "no_such_case.prm").string();
  try {
    parse_case_file(path);
    FAIL() << "a missing deck was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), 0U);
    EXPECT_EQ(e.entry(), "");
    EXPECT_EQ(std::string(e.what()), path + ": no such deck file");
  }
}

TEST_F(DeckTest, HopperAngleOfNinetyIsRejected) {
  const auto e = expect_error(
      "subsection Geometry\n"
      "  set Hopper angle = 90\n"
      "end\n",
      2, "Geometry/Hopper angle");
  EXPECT_TRUE(contains(e, "strictly between 0 and 90"));
}

TEST_F(DeckTest, NoFillMassAndNoFillCountIsRejected) {
  expect_error(
      "subsection Procedure\n"
      "  set Fill count = 0\n"
      "  set Fill mass  = 0\n"
      "end\n",
      3, "Procedure/Fill mass");
}

TEST_F(DeckTest, UnclosedSubsectionIsRejected) {
  const auto e = expect_error(
      "subsection Run\n"
      "  set Seed = 3\n"
      "end\n"
      "subsection Output\n"
      "  set Snapshot interval = 0\n",
      4, "Output");
  EXPECT_TRUE(contains(e, "never closed"));
}

TEST_F(DeckTest, EntrySetTwiceIsRejected) {
  const auto e = expect_error(
      "subsection Run\n"
      "  set Seed = 3\n"
      "  set Seed = 4\n"
      "end\n",
      3, "Run/Seed");
  EXPECT_TRUE(contains(e, "first on line 2"));
}

TEST_F(DeckTest, SelectionOutsideItsOptionsIsRejected) {
  const auto e = expect_error(
      "subsection Contact model\n"
      "  set Rolling resistance = type B\n"
      "end\n",
      2, "Contact model/Rolling resistance");
  EXPECT_TRUE(contains(e, "one of none|type A|type C"));
}

TEST(DeckText, ErrorsCarryTheGivenName) {
  try {
    parse_case_text("subsection Run\n  set Seeds = 1\nend\n", "inline.prm");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "inline.prm");
    EXPECT_EQ(e.line(), 2U);
    EXPECT_EQ(e.entry(), "Run/Seeds");
  }
}

// ---------------------------------------------------------------------------------------------
// Good input
// ---------------------------------------------------------------------------------------------

TEST(ReferenceDeck, ParsesWithTheDocumentedValues) {
  const CaseParameters c = parse_case_file(kReferenceDeck);
  EXPECT_EQ(c.source, kReferenceDeck);
  EXPECT_DOUBLE_EQ(c.geometry.barrel_inner_diameter_m, 0.150);
  EXPECT_DOUBLE_EQ(c.geometry.barrel_height_m, 0.500);
  EXPECT_DOUBLE_EQ(c.geometry.hopper_angle_deg, 55.0);
  EXPECT_EQ(c.geometry.hopper_angle_convention, "to horizontal");
  EXPECT_DOUBLE_EQ(c.geometry.orifice_diameter_m, 0.040);
  EXPECT_DOUBLE_EQ(c.geometry.barrel_wall_thickness_m, 0.003);
  EXPECT_DOUBLE_EQ(c.geometry.hopper_wall_thickness_m, 0.003);
  EXPECT_EQ(c.geometry.wall_mesh, "generated");

  EXPECT_DOUBLE_EQ(c.bean.moisture_content_pct, 12.0);
  EXPECT_EQ(c.bean.shape, "sphere");
  EXPECT_DOUBLE_EQ(c.bean.diameter_m, 7.88e-3);
  EXPECT_DOUBLE_EQ(c.bean.youngs_modulus_Pa, 2932.9e6);
  EXPECT_DOUBLE_EQ(c.bean.poisson_ratio, 0.138);
  EXPECT_DOUBLE_EQ(c.bean.density_kg_m3, 1200.0);

  EXPECT_DOUBLE_EQ(c.particle_wall.restitution, 0.367);
  EXPECT_DOUBLE_EQ(c.particle_wall.friction, 0.267);
  EXPECT_DOUBLE_EQ(c.particle_wall.rolling_friction, 0.043);
  EXPECT_DOUBLE_EQ(c.particle_particle.restitution, 0.367);
  EXPECT_DOUBLE_EQ(c.particle_particle.friction, 0.3);
  EXPECT_DOUBLE_EQ(c.particle_particle.rolling_friction, 0.05);

  EXPECT_EQ(c.contact_model.normal_tangential_law, "hertz-mindlin");
  EXPECT_EQ(c.contact_model.rolling_resistance, "type A");
  EXPECT_DOUBLE_EQ(c.integration.reduced_youngs_modulus_Pa, 5e7);
  EXPECT_DOUBLE_EQ(c.integration.time_step_s, 2e-5);

  EXPECT_EQ(c.procedure.fill_count, 1500U);
  EXPECT_DOUBLE_EQ(c.procedure.insertion_rate_per_s, 3000.0);
  EXPECT_DOUBLE_EQ(c.procedure.max_discharge_time_s, 20.0);
  EXPECT_DOUBLE_EQ(c.output.snapshot_interval_s, 0.1);
  EXPECT_DOUBLE_EQ(c.output.load_cell_interval_s, 0.01);
}

TEST(ReferenceDeck, EmbeddedDefaultIsTheQuickPreset) {
  const std::string quick = std::string(SILO_SOURCE_DIR) + "/cases/paper/soy12_d40_quick.prm";
  std::ifstream in(quick, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  EXPECT_EQ(std::string(silo::app::embedded_default_case_text()), text.str());
  const CaseParameters embedded =
      parse_case_text(silo::app::embedded_default_case_text(), silo::app::embedded_default_case_name());
  EXPECT_EQ(embedded.source, silo::app::embedded_default_case_name());
  expect_same(embedded, parse_case_file(quick));
}

TEST(Template, ParsesBackToTheDefaults) {
  std::ostringstream out;
  silo::app::print_parameter_template(out);
  const std::string text = out.str();
  EXPECT_EQ(text.rfind("# ", 0), 0U);
  EXPECT_NE(text.find("SI"), std::string::npos);
  EXPECT_NE(text.find("subsection Particle-wall"), std::string::npos);
  EXPECT_NE(text.find("set Reduced Young's modulus"), std::string::npos);
  const CaseParameters parsed = parse_case_text(text, "template.prm");
  expect_same(parsed, CaseParameters{});
  // Every entry of the template is in as_parsed, and as_parsed is every entry of the template.
  std::size_t set_lines = 0;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);)
    if (line.find_first_not_of(' ') != std::string::npos &&
        line.compare(line.find_first_not_of(' '), 4, "set ") == 0)
      ++set_lines;
  std::size_t entries = 0;
  for (const auto& subsection : parsed.as_parsed) entries += subsection.size();
  EXPECT_EQ(entries, set_lines);
  EXPECT_EQ(parsed.as_parsed.size(), 13U);  // the thirteen subsections of README.md
}

TEST(AsParsed, RecordsEveryEntryAsWritten) {
  const CaseParameters c = parse_case_file(kReferenceDeck);
  ASSERT_TRUE(c.as_parsed.contains("Geometry"));
  EXPECT_EQ(c.as_parsed.at("Geometry").at("Orifice diameter"), "0.040");
  EXPECT_EQ(c.as_parsed.at("Integration").at("Reduced Young's modulus"), "5e7");
  EXPECT_EQ(c.as_parsed.at("Contact model").at("Rolling resistance"), "type A");
  for (const char* subsection : {"Run", "Geometry", "Bean", "Wall material", "Particle-particle",
                                 "Particle-wall", "Contact model", "Integration", "Procedure", "Output"})
    EXPECT_TRUE(c.as_parsed.contains(subsection)) << subsection;
}

TEST(AsParsed, HoldsDefaultsForEntriesTheDeckLeftOut) {
  const CaseParameters c = parse_case_text("subsection Run\n  set Seed = 7\nend\n", "short.prm");
  EXPECT_EQ(c.run.seed, 7U);
  EXPECT_EQ(c.as_parsed.at("Run").at("Seed"), "7");
  EXPECT_EQ(c.as_parsed.at("Geometry").at("Orifice diameter"), "0.04");
  EXPECT_EQ(c.as_parsed.at("Procedure").at("Insertion rate"), "4000");
}

TEST(HopperAngle, HalfAngleConventionIsKeptAsWritten) {
  const CaseParameters c = parse_case_text(
      "subsection Geometry\n"
      "  set Hopper angle            = 35\n"
      "  set Hopper angle convention = half-angle from vertical\n"
      "end\n",
      "half_angle.prm");
  EXPECT_DOUBLE_EQ(c.geometry.hopper_angle_deg, 35.0);
  EXPECT_EQ(c.geometry.hopper_angle_convention, "half-angle from vertical");
}

}  // namespace

namespace {

// The study's twelve conditions and the quick preset (cases/paper/, written by make_decks.py): each
// deck parses and checks, and carries its condition and the bean model the issue asks for.
TEST(PaperDecks, EveryConditionParsesWithItsBeanModel) {
  int decks = 0;
  for (const int moisture : {12, 20, 40, 60})
    for (const int orifice : {40, 50, 60}) {
      const std::string file = std::string(SILO_SOURCE_DIR) + "/cases/paper/soy" + std::to_string(moisture) +
                               "_d" + std::to_string(orifice) + ".prm";
      const silo::app::CaseParameters c = silo::app::parse_case_file(file);
      EXPECT_DOUBLE_EQ(c.bean.moisture_content_pct, moisture) << file;
      EXPECT_DOUBLE_EQ(c.geometry.orifice_diameter_m, orifice * 1e-3) << file;
      EXPECT_EQ(c.bean.shape, moisture >= 40 ? "clump" : "sphere") << file;
      EXPECT_EQ(c.procedure.fill_count, 0u) << file;  // the study's 7 kg
      EXPECT_DOUBLE_EQ(c.procedure.fill_mass_kg, 7.0) << file;
      ++decks;
    }
  EXPECT_EQ(decks, 12);
  const silo::app::CaseParameters quick =
      silo::app::parse_case_file(std::string(SILO_SOURCE_DIR) + "/cases/paper/soy12_d40_quick.prm");
  EXPECT_EQ(quick.procedure.fill_count, 1500u);
  EXPECT_DOUBLE_EQ(quick.particle_particle.friction, 0.45);      // Boac et al. 2010, written in the deck
  EXPECT_DOUBLE_EQ(quick.particle_particle.restitution, 0.434);  // the study's bean-on-bean pendulum value
}

}  // namespace
