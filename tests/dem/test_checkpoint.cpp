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

  explicit GateBox(bool with_clumps = true) {
    sim = std::make_unique<Simulation>(testing::small_box_settings(2e-5, 0.1));
    const int m = sim->add_material({"bean", 1200.0, 5e7, 0.138});
    const int w = sim->add_material(testing::acrylic());
    sim->set_interaction(m, m, {0.4, 0.3, 0.05});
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
