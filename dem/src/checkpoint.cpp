// The checkpoint stream (checkpoint.hpp) and the state of the DEM system and its walls.
#include "silo/dem/checkpoint.hpp"

#include "silo/dem/simulation.hpp"

#include <cstring>
#include <type_traits>

namespace silo::dem {
namespace {

constexpr char magic[8] = {'S', 'I', 'L', 'O', 'C', 'K', 'P', 'T'};
constexpr std::string_view end_mark = "end of checkpoint";

}  // namespace

// ---- stream ----------------------------------------------------------------------------------

CheckpointWriter::CheckpointWriter(std::ostream& out) : out_(out) {
  bytes(magic, sizeof magic);
  value(format_version);
}

void CheckpointWriter::bytes(const void* data, std::size_t size) {
  out_.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
}

void CheckpointWriter::text(std::string_view s) {
  const std::uint64_t n = s.size();
  value(n);
  bytes(s.data(), s.size());
}

void CheckpointWriter::section(std::string_view name) { text(name); }

void CheckpointWriter::finish() {
  section(end_mark);
  out_.flush();
  if (!out_) throw CheckpointError("checkpoint: writing failed (disk full?)");
}

CheckpointReader::CheckpointReader(std::istream& in, std::string source)
    : in_(in), source_(std::move(source)) {
  char m[sizeof magic] = {};
  in_.read(m, sizeof m);
  if (!in_ || std::memcmp(m, magic, sizeof magic) != 0) fail("not a silo checkpoint");
  const auto version = value<std::uint32_t>();
  if (version != CheckpointWriter::format_version)
    fail("format version " + std::to_string(version) + ", this build reads version " +
         std::to_string(CheckpointWriter::format_version));
}

void CheckpointReader::bytes(void* data, std::size_t size) {
  in_.read(static_cast<char*>(data), static_cast<std::streamsize>(size));
  if (static_cast<std::size_t>(in_.gcount()) != size) fail("truncated");
}

std::string CheckpointReader::text() {
  const auto n = value<std::uint64_t>();
  if (n > (1u << 20)) fail("a text entry is implausibly long");
  std::string s(n, '\0');
  if (n > 0) bytes(s.data(), n);
  return s;
}

void CheckpointReader::section(std::string_view name) {
  const std::string found = text();
  if (found != name) fail("expected section '" + std::string(name) + "', found '" + found + "'");
  section_ = found;
}

void CheckpointReader::fail(const std::string& what) const {
  throw CheckpointError(source_ + ": checkpoint section '" + section_ + "': " + what);
}

void CheckpointReader::finish() { section(end_mark); }

// ---- walls -----------------------------------------------------------------------------------

namespace {

/// FNV-1a over the bytes of an array: a fingerprint of a mesh's set-up.
template <typename T>
std::uint64_t fingerprint(const std::vector<T>& v, std::uint64_t h = 0xcbf29ce484222325ull) {
  const auto* bytes = reinterpret_cast<const unsigned char*>(v.data());
  for (std::size_t i = 0; i < v.size() * sizeof(T); ++i) h = (h ^ bytes[i]) * 0x100000001b3ull;
  return h;
}

}  // namespace

std::uint64_t TriangleMeshWall::shape_fingerprint() const {
  // What a rigid translation leaves alone: the topology, the normals, the areas and the regions.
  return fingerprint(regions_, fingerprint(areas_, fingerprint(normals_, fingerprint(triangles_))));
}

void TriangleMeshWall::save_state(CheckpointWriter& out) const {
  out.text(name_);
  out.value(shape_fingerprint());
  out.value(static_cast<std::uint64_t>(triangles_.size()));
  out.array(vertices_);
  out.value(velocity_);
  out.value(enabled_);
  out.value(revision_);
}

void TriangleMeshWall::load_state(CheckpointReader& in) {
  const std::string name = in.text();
  in.expect(name == name_, "wall '" + name + "' where this system has '" + name_ + "'");
  in.expect(in.value<std::uint64_t>() == shape_fingerprint(),
            "wall '" + name_ + "' has another mesh than the one the run started with");
  in.expect(in.value<std::uint64_t>() == triangles_.size(), "wall '" + name_ + "' has another mesh");
  std::vector<Vec3> vertices;
  in.array(vertices);
  in.expect(vertices.size() == vertices_.size(), "wall '" + name_ + "' has another mesh");
  vertices_ = std::move(vertices);
  in.value(velocity_);
  in.value(enabled_);
  in.value(revision_);
}

// ---- the DEM system --------------------------------------------------------------------------
//
// Everything that changes while the system runs is saved, the neighbour lists and their
// bookkeeping included: rebuilding them on resume would order the pairs differently, and the
// forces would be summed in another order (round-off apart, the same physics; bitwise, not).
// Derived set-up (the pair table of contact coefficients, the element numbering of the walls)
// is left as the freshly built system has it.

/// The mutable state in the order of the stream, one list for saving and loading: Self is a const
/// Simulation with a CheckpointWriter, a Simulation with a CheckpointReader.
template <typename Self, typename Io>
void Simulation::transfer_state(Self& self, Io& io) {
  constexpr bool saving = std::is_same_v<Io, CheckpointWriter>;
  io.section("dem clock");
  io.value(self.time_s_);
  io.value(self.steps_);
  io.value(self.lists_valid_);
  io.value(self.forces_valid_);

  io.section("dem walls");
  for (auto& w : self.walls_) {
    if constexpr (saving)
      w.save_state(io);
    else
      w.load_state(io);
  }
  for (auto& p : self.planes_) {
    io.value(p.point_m);
    io.value(p.normal);
    io.value(p.velocity);
    io.value(p.enabled);
  }

  io.section("dem bodies");
  io.array(self.body_id_);
  io.array(self.body_shape_);
  io.array(self.position_);
  io.array(self.velocity_);
  io.array(self.angular_momentum_);
  io.array(self.angular_velocity_);
  io.array(self.orientation_);
  io.array(self.mass_);
  io.array(self.inverse_mass_);
  io.array(self.inverse_inertia_);
  io.array(self.force_);
  io.array(self.torque_);
  io.array(self.body_first_sphere_);
  io.array(self.body_num_spheres_);
  io.value(self.next_body_id_);

  io.section("dem spheres");
  io.array(self.sphere_body_);
  io.array(self.sphere_offset_);
  io.array(self.sphere_radius_);
  io.array(self.sphere_material_);
  io.array(self.sphere_id_);
  io.array(self.sphere_position_);
  io.array(self.sphere_velocity_);
  io.array(self.sphere_force_);
  io.array(self.sphere_torque_);
  io.array(self.sphere_position_at_build_);
  io.array(self.wall_slots_);
  io.array(self.wall_slot_count_);
  io.value(self.next_sphere_id_);

  io.section("dem neighbour search");
  io.value(self.skin_);
  io.value(self.cell_size_);
  io.value(self.inverse_cell_size_);
  io.value(self.cells_);
  io.value(self.grid_ready_);
  io.value(self.history_saved_);
  io.array(self.cell_start_);
  io.array(self.cell_spheres_);
  io.array(self.sphere_cell_);
  io.value(self.rebuilds_since_reorder_);
  io.value(self.wall_displacement_since_build_);
  io.array(self.pair_start_);
  io.array(self.pair_b_);
  io.array(self.pair_a_);
  io.array(self.pair_tangential_spring_);
  io.array(self.pair_rolling_spring_);
  io.array(self.pair_bridge_);
  io.array(self.pair_load_);
  io.array(self.reverse_start_);
  io.array(self.pair_reverse_slot_);
  io.array(self.pair_group_of_);
  io.array(self.pair_group_start_);
  io.array(self.pair_group_members_);
  io.array(self.pair_touch_normal_);
  io.array(self.body_wall_start_);
  io.array(self.body_wall_sphere_);
  io.array(self.body_wall_normal_);
  io.array(self.saved_start_);
  io.array(self.saved_partner_);
  io.array(self.saved_tangential_spring_);
  io.array(self.saved_rolling_spring_);
  io.array(self.saved_bridge_);
  io.array(self.cell_triangle_start_);
  io.array(self.cell_triangles_);
  io.value(self.walls_binned_);
  io.array(self.binned_wall_revision_);
  io.array(self.wall_enabled_at_build_);
  io.array(self.candidate_start_);
  io.array(self.candidate_element_);

  io.section("dem wall loads");
  io.array(self.wall_impulse_);
  io.array(self.wall_force_);
  io.value(self.impulse_window_s_);
  io.value(self.stats_);
}

void Simulation::save_state(CheckpointWriter& out) const {
  out.section("dem system set-up");
  out.value(static_cast<std::uint64_t>(materials_.size()));
  out.value(static_cast<std::uint64_t>(shapes_.size()));
  out.value(static_cast<std::uint64_t>(walls_.size()));
  out.value(static_cast<std::uint64_t>(planes_.size()));
  out.value(settings_.time_step_s);
  out.value(static_cast<std::uint32_t>(settings_.rolling_resistance));
  transfer_state(*this, out);
}

void Simulation::load_state(CheckpointReader& in) {
  in.section("dem system set-up");
  const auto count = [&](std::size_t here, const char* what) {
    const auto there = in.value<std::uint64_t>();
    in.expect(there == here, std::string("the checkpoint's system has ") + std::to_string(there) + " " +
                                 what + ", this one " + std::to_string(here));
  };
  count(materials_.size(), "materials");
  count(shapes_.size(), "particle shapes");
  count(walls_.size(), "wall meshes");
  count(planes_.size(), "planes");
  const auto dt = in.value<double>();
  in.expect(dt == settings_.time_step_s, "the checkpoint's time step is " + std::to_string(dt) +
                                             " s, this system's " + std::to_string(settings_.time_step_s) +
                                             " s");

  const auto rolling = in.value<std::uint32_t>();
  in.expect(rolling == static_cast<std::uint32_t>(settings_.rolling_resistance),
            std::string("the checkpoint's rolling resistance model differs from this system's (") +
                to_string(settings_.rolling_resistance) + ")");

  transfer_state(*this, in);

  const std::size_t nb = body_id_.size();
  in.expect(body_shape_.size() == nb && position_.size() == nb && velocity_.size() == nb &&
                angular_momentum_.size() == nb && angular_velocity_.size() == nb &&
                orientation_.size() == nb && mass_.size() == nb && inverse_mass_.size() == nb &&
                inverse_inertia_.size() == nb && force_.size() == nb && torque_.size() == nb &&
                body_first_sphere_.size() == nb && body_num_spheres_.size() == nb,
            "the body arrays differ in length");
  for (const int shape : body_shape_)
    in.expect(shape >= 0 && shape < static_cast<int>(shapes_.size()), "a body of an unknown shape");
  const std::size_t ns = sphere_body_.size();
  in.expect(sphere_offset_.size() == ns && sphere_radius_.size() == ns && sphere_material_.size() == ns &&
                sphere_id_.size() == ns && sphere_position_.size() == ns && sphere_velocity_.size() == ns &&
                sphere_force_.size() == ns && sphere_torque_.size() == ns &&
                sphere_position_at_build_.size() == ns && wall_slot_count_.size() == ns,
            "the sphere arrays differ in length");
  const std::size_t np = pair_b_.size();
  in.expect(pair_a_.size() == np && pair_tangential_spring_.size() == np &&
                pair_rolling_spring_.size() == (rolling_has_spring() ? np : 0) && pair_bridge_.size() == np &&
                pair_load_.size() == np && pair_reverse_slot_.size() == np,
            "the pair arrays differ in length");
  for (const std::uint8_t slots : wall_slot_count_)
    in.expect(slots <= max_wall_contacts_per_sphere, "a sphere with more wall contacts than it can hold");
  index_wall_slots();
  in.expect(wall_slot_start_.back() == wall_slots_.size(), "the wall contacts do not match their counts");
  in.expect(wall_impulse_.size() == num_wall_elements() && wall_force_.size() == num_wall_elements(),
            "the wall loads are for another number of wall elements");
}

}  // namespace silo::dem
