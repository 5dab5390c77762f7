// Checkpoints: a system saved at any step and restored into a freshly set-up twin steps on to the
// bitwise same state as the original; a checkpoint of another system is refused by name.
#include "dem_test_support.hpp"

#include "silo/dem/checkpoint.hpp"
#include "silo/dem/insertion.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <sstream>
#include <vector>

namespace silo::dem {
namespace {

/// Spheres and three-sphere clumps rained onto a gate (a mesh that slides away after a while)
/// inside a cylinder, falling onto a floor plane; bodies that fall below z = 0.005 are removed.
/// Everything the neighbour search keeps between steps is exercised: rebuilds, reordering,
/// history carried over removals, a moving and then disabled mesh, plane contacts.
struct GateBox {
  std::unique_ptr<Simulation> sim;
  int gate = -1;
  std::unique_ptr<RainInserter> spheres, clumps;

  explicit GateBox(bool with_clumps = true,
                   SimulationSettings settings = testing::small_box_settings(2e-5, 0.1),
                   double liquid_bridge_volume_m3 = 0.0) {
    sim = std::make_unique<Simulation>(settings);
    const int m = sim->add_material({"bean", 1200.0, 5e7, 0.138});
    const int w = sim->add_material(testing::acrylic());
    InteractionProperties bean_bean{0.4, 0.3, 0.05};
    bean_bean.liquid_bridge_volume_m3 = liquid_bridge_volume_m3;
    sim->set_interaction(m, m, bean_bean);
    sim->set_interaction(m, w, {0.4, 0.27, 0.04});
    sim->add_wall(TriangleMeshWall("sides", testing::cylinder_inner_surface(0.04, 0.1, 24, 8), w));
    gate = sim->add_wall(TriangleMeshWall("gate", testing::flat_square(0.1, 6, 0.02), w));
    sim->add_plane(testing::floor_plane(w));
    const int sphere = sim->add_shape(make_sphere_shape(0.008, 1200.0, m));
    RainInsertionSettings fill;
    fill.region = {0.0, 0.0, 0.025, 0.05, 0.08};
    fill.rate_per_s = 4000;
    fill.target_count = 60;
    fill.seed = 5;
    spheres = std::make_unique<RainInserter>(fill, sphere);
    if (with_clumps) {
      const int clump = sim->add_shape(make_three_sphere_bean(0.0146, 0.0087, 0.0097, 1200.0, m));
      fill.seed = 6;
      clumps = std::make_unique<RainInserter>(fill, clump);
    }
  }

  /// The steps [from, to) of the scripted run.
  void advance(int from, int to) {
    for (int k = from; k < to; ++k) {
      spheres->insert_due(*sim);
      if (clumps) clumps->insert_due(*sim);
      if (k == 3000) sim->wall(gate).set_velocity(Vec3(0.5, 0.0, 0.0));
      if (k == 3200) {
        sim->wall(gate).set_velocity(Vec3::Zero());
        sim->wall(gate).set_enabled(false);
      }
      sim->step();
      if (k % 500 == 499)
        sim->remove_bodies_if([&](std::size_t b) { return sim->body_position(b).z() < 0.005; });
    }
  }

  void save(std::ostream& out) const {
    CheckpointWriter w(out);
    sim->save_state(w);
    spheres->save_state(w);
    if (clumps) clumps->save_state(w);
    w.finish();
  }
  void load(std::istream& in) {
    CheckpointReader r(in, "test checkpoint");
    sim->load_state(r);
    spheres->load_state(r);
    if (clumps) clumps->load_state(r);
    r.finish();
  }

  std::vector<double> state() const {
    std::vector<double> s = testing::dynamic_state(*sim);
    s.push_back(sim->time_s());
    s.push_back(static_cast<double>(sim->steps_done()));
    s.push_back(sim->wall(gate).vertices()[0].x());
    s.push_back(static_cast<double>(sim->neighbor_statistics().rebuilds));
    return s;
  }
};

constexpr int end_step = 5000;

TEST(Checkpoint, ARestoredSystemStepsOnBitwiseAsTheOriginal) {
  GateBox reference;
  reference.advance(0, end_step);
  const std::vector<double> expected = reference.state();
  ASSERT_GT(reference.sim->num_bodies(), 20u);
  ASSERT_FALSE(reference.sim->wall(reference.gate).enabled());

  // Saved while raining, while the gate slides, after it has gone and just after a removal.
  for (const int at : {1200, 3100, 3700, 4500}) {
    GateBox original;
    original.advance(0, at);
    std::stringstream file;
    original.save(file);
    original.advance(at, end_step);
    GateBox twin;
    twin.load(file);
    twin.advance(at, end_step);
    EXPECT_EQ(twin.state(), expected) << "saved at step " << at;
    EXPECT_EQ(original.state(), expected) << "saving changed the original (step " << at << ")";
  }
}

// Wet beans: the capillary bridges (standing between beans apart as well as touching) are saved
// with the rest; a twin restored from the file steps on bitwise as the original.
TEST(Checkpoint, CapillaryBridgesAreSavedAndRestored) {
  constexpr double bridge_volume_m3 = 1e-10;
  GateBox reference(true, testing::small_box_settings(2e-5, 0.1), bridge_volume_m3);
  reference.advance(0, 4000);
  GateBox original(true, testing::small_box_settings(2e-5, 0.1), bridge_volume_m3);
  original.advance(0, 2500);
  std::stringstream file;
  original.save(file);
  GateBox twin(true, testing::small_box_settings(2e-5, 0.1), bridge_volume_m3);
  twin.load(file);
  twin.advance(2500, 4000);
  EXPECT_EQ(twin.state(), reference.state());
  // The bridges changed the trajectory: the dry box is elsewhere by then.
  GateBox dry;
  dry.advance(0, 4000);
  EXPECT_NE(dry.state(), reference.state());
}

SimulationSettings type_c_settings() {
  SimulationSettings s = testing::small_box_settings(2e-5, 0.1);
  s.rolling_resistance = RollingResistanceModel::epsd;
  return s;
}

TEST(Checkpoint, TypeCRollingSpringsAreSavedAndAnotherRollingModelIsRefused) {
  GateBox reference(true, type_c_settings());
  reference.advance(0, 4000);
  GateBox original(true, type_c_settings());
  original.advance(0, 2500);
  std::stringstream file;
  original.save(file);
  const std::string bytes = file.str();
  GateBox twin(true, type_c_settings());
  std::istringstream in(bytes);
  twin.load(in);
  twin.advance(2500, 4000);
  EXPECT_EQ(twin.state(), reference.state());

  GateBox type_a;  // the same system with type A rolling resistance
  std::istringstream in_a(bytes);
  try {
    type_a.load(in_a);
    FAIL() << "a checkpoint with type C rolling springs was loaded into a type A system";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("rolling resistance"), std::string::npos) << e.what();
  }
}

// The contact histories carry over every rebuild of the neighbour lists by global id (the
// tangential springs, for type C the rolling springs, and the capillary bridges): a twin whose skin is a
// fifth as thick rebuilds its lists about twice as often and follows the bitwise same trajectory. The cell
// grid is one cell in both (a box smaller than a cell; the particles outside it are clamped into it) and
// neither reorders its bodies, so that both list the touching pairs in the same order.
TEST(NeighbourLists, TheContactHistoryCarriesOverEveryRebuild) {
  // Dry with either rolling model, and wet (capillary bridges, which outlive the contact).
  for (const auto& variant :
       {std::pair{RollingResistanceModel::constant_torque, 0.0}, std::pair{RollingResistanceModel::epsd, 0.0},
        std::pair{RollingResistanceModel::constant_torque, 1e-10}}) {
    const RollingResistanceModel rolling = variant.first;
    const double bridge_volume_m3 = variant.second;
    auto settings = [&](double skin_m) {
      SimulationSettings s = testing::small_box_settings(2e-5, 0.001);
      s.rolling_resistance = rolling;
      s.skin_m = skin_m;
      s.reorder_every_rebuilds = 0;
      return s;
    };
    GateBox thick(true, settings(0.005), bridge_volume_m3), thin(true, settings(0.001), bridge_volume_m3);
    // To step 3000 the beans rain onto the closed gate and settle on it; then it slides away.
    thick.advance(0, 3000);
    thin.advance(0, 3000);
    EXPECT_GT(thick.sim->neighbor_statistics().contacts, 20u) << to_string(rolling);
    EXPECT_EQ(testing::dynamic_state(*thin.sim), testing::dynamic_state(*thick.sim)) << to_string(rolling);
    thick.advance(3000, 4000);
    thin.advance(3000, 4000);
    const double rebuilds_thick = static_cast<double>(thick.sim->neighbor_statistics().rebuilds);
    const double rebuilds_thin = static_cast<double>(thin.sim->neighbor_statistics().rebuilds);
    // Every insertion rebuilds the lists in both (about 120 of them); the rest come from the skin.
    EXPECT_GT(rebuilds_thin, 1.5 * rebuilds_thick) << to_string(rolling);
    EXPECT_EQ(testing::dynamic_state(*thin.sim), testing::dynamic_state(*thick.sim)) << to_string(rolling);
  }
}

TEST(Checkpoint, AnotherSystemATruncatedFileAndAnotherFormatAreRefusedByName) {
  GateBox original;
  original.advance(0, 1500);
  std::stringstream file;
  original.save(file);
  const std::string bytes = file.str();

  GateBox spheres_only(false);  // one shape fewer
  std::istringstream in1(bytes);
  try {
    spheres_only.load(in1);
    FAIL() << "a checkpoint of a system with another set-up was accepted";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("test checkpoint"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("particle shapes"), std::string::npos) << e.what();
  }

  // The same counts, another mesh: a wider gate (a translated one would be the same mesh).
  std::istringstream in_mesh(bytes);
  {
    auto settings = testing::small_box_settings(2e-5, 0.1);
    Simulation sim(settings);
    const int m = sim.add_material({"bean", 1200.0, 5e7, 0.138});
    const int w = sim.add_material(testing::acrylic());
    sim.set_interaction(m, m, {0.4, 0.3, 0.05});
    sim.set_interaction(m, w, {0.4, 0.27, 0.04});
    sim.add_wall(TriangleMeshWall("sides", testing::cylinder_inner_surface(0.04, 0.1, 24, 8), w));
    sim.add_wall(TriangleMeshWall("gate", testing::flat_square(0.12, 6, 0.02), w));
    sim.add_plane(testing::floor_plane(w));
    sim.add_shape(make_sphere_shape(0.008, 1200.0, m));
    sim.add_shape(make_three_sphere_bean(0.0146, 0.0087, 0.0097, 1200.0, m));
    CheckpointReader r(in_mesh, "test checkpoint");
    try {
      sim.load_state(r);
      FAIL() << "a checkpoint of a system with another gate mesh was accepted";
    } catch (const CheckpointError& e) {
      EXPECT_NE(std::string(e.what()).find("another mesh"), std::string::npos) << e.what();
    }
  }

  GateBox twin;
  std::istringstream in2(bytes.substr(0, bytes.size() / 2));
  try {
    twin.load(in2);
    FAIL() << "a truncated checkpoint was accepted";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }

  std::string other_version = bytes;
  other_version[8] = static_cast<char>(other_version[8] + 1);  // the format version follows the magic
  std::istringstream in3(other_version);
  EXPECT_THROW(twin.load(in3), CheckpointError);
  std::istringstream in4("not a checkpoint at all");
  EXPECT_THROW(twin.load(in4), CheckpointError);
}

}  // namespace
}  // namespace silo::dem
