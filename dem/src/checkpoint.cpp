// The checkpoint stream (checkpoint.hpp) and the state of the DEM system and its walls.
#include "silo/dem/checkpoint.hpp"

#include "silo/dem/simulation.hpp"

#include <cstring>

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

void Simulation::save_state(CheckpointWriter& out) const {
  out.section("dem system set-up");
  out.value(static_cast<std::uint64_t>(materials_.size()));
  out.value(static_cast<std::uint64_t>(shapes_.size()));
  out.value(static_cast<std::uint64_t>(walls_.size()));
  out.value(static_cast<std::uint64_t>(planes_.size()));
  out.value(settings_.time_step_s);

  out.section("dem clock");
  out.value(time_s_);
  out.value(steps_);
  out.value(lists_valid_);
  out.value(forces_valid_);

  out.section("dem walls");
  for (const auto& w : walls_) w.save_state(out);
  for (const auto& p : planes_) {
    out.value(p.point_m);
    out.value(p.normal);
    out.value(p.velocity);
    out.value(p.enabled);
  }

  out.section("dem bodies");
  out.array(body_id_);
  out.array(body_shape_);
  out.array(position_);
  out.array(velocity_);
  out.array(angular_momentum_);
  out.array(angular_velocity_);
  out.array(orientation_);
  out.array(mass_);
  out.array(inverse_mass_);
  out.array(inverse_inertia_);
  out.array(force_);
  out.array(torque_);
  out.array(body_first_sphere_);
  out.array(body_num_spheres_);
  out.value(next_body_id_);

  out.section("dem spheres");
  out.array(sphere_body_);
  out.array(sphere_offset_);
  out.array(sphere_radius_);
  out.array(sphere_material_);
  out.array(sphere_id_);
  out.array(sphere_position_);
  out.array(sphere_velocity_);
  out.array(sphere_force_);
  out.array(sphere_torque_);
  out.array(sphere_position_at_build_);
  out.array(wall_slots_);
  out.array(wall_slot_count_);
  out.value(next_sphere_id_);

  out.section("dem neighbour search");
  out.value(skin_);
  out.value(cell_size_);
  out.value(inverse_cell_size_);
  out.value(cells_);
  out.value(grid_ready_);
  out.value(history_saved_);
  out.array(cell_start_);
  out.array(cell_spheres_);
  out.array(sphere_cell_);
  out.value(rebuilds_since_reorder_);
  out.value(wall_displacement_since_build_);
  out.array(pair_start_);
  out.array(pair_b_);
  out.array(pair_a_);
  out.array(pair_history_);
  out.array(pair_load_);
  out.array(reverse_start_);
  out.array(reverse_pair_);
  out.array(pair_group_of_);
  out.array(pair_group_start_);
  out.array(pair_group_members_);
  out.array(pair_touch_normal_);
  out.array(body_wall_start_);
  out.array(body_wall_sphere_);
  out.array(body_wall_normal_);
  out.array(saved_start_);
  out.array(saved_partner_);
  out.array(saved_history_);
  out.array(cell_triangle_start_);
  out.array(cell_triangles_);
  out.value(walls_binned_);
  out.array(binned_wall_revision_);
  out.array(wall_enabled_at_build_);
  out.array(candidate_start_);
  out.array(candidate_element_);

  out.section("dem wall loads");
  out.array(wall_impulse_);
  out.array(wall_force_);
  out.value(impulse_window_s_);
  out.value(stats_);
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

  in.section("dem clock");
  in.value(time_s_);
  in.value(steps_);
  in.value(lists_valid_);
  in.value(forces_valid_);

  in.section("dem walls");
  for (auto& w : walls_) w.load_state(in);
  for (auto& p : planes_) {
    in.value(p.point_m);
    in.value(p.normal);
    in.value(p.velocity);
    in.value(p.enabled);
  }

  in.section("dem bodies");
  in.array(body_id_);
  in.array(body_shape_);
  in.array(position_);
  in.array(velocity_);
  in.array(angular_momentum_);
  in.array(angular_velocity_);
  in.array(orientation_);
  in.array(mass_);
  in.array(inverse_mass_);
  in.array(inverse_inertia_);
  in.array(force_);
  in.array(torque_);
  in.array(body_first_sphere_);
  in.array(body_num_spheres_);
  in.value(next_body_id_);
  const std::size_t nb = body_id_.size();
  in.expect(body_shape_.size() == nb && position_.size() == nb && velocity_.size() == nb &&
                angular_momentum_.size() == nb && angular_velocity_.size() == nb &&
                orientation_.size() == nb && mass_.size() == nb && inverse_mass_.size() == nb &&
                inverse_inertia_.size() == nb && force_.size() == nb && torque_.size() == nb &&
                body_first_sphere_.size() == nb && body_num_spheres_.size() == nb,
            "the body arrays differ in length");
  for (const int s : body_shape_)
    in.expect(s >= 0 && s < static_cast<int>(shapes_.size()), "a body of an unknown shape");

  in.section("dem spheres");
  in.array(sphere_body_);
  in.array(sphere_offset_);
  in.array(sphere_radius_);
  in.array(sphere_material_);
  in.array(sphere_id_);
  in.array(sphere_position_);
  in.array(sphere_velocity_);
  in.array(sphere_force_);
  in.array(sphere_torque_);
  in.array(sphere_position_at_build_);
  in.array(wall_slots_);
  in.array(wall_slot_count_);
  in.value(next_sphere_id_);
  const std::size_t ns = sphere_body_.size();
  in.expect(sphere_offset_.size() == ns && sphere_radius_.size() == ns && sphere_material_.size() == ns &&
                sphere_id_.size() == ns && sphere_position_.size() == ns && sphere_velocity_.size() == ns &&
                sphere_force_.size() == ns && sphere_torque_.size() == ns &&
                sphere_position_at_build_.size() == ns && wall_slot_count_.size() == ns &&
                wall_slots_.size() == ns * max_wall_contacts_per_sphere,
            "the sphere arrays differ in length");

  in.section("dem neighbour search");
  in.value(skin_);
  in.value(cell_size_);
  in.value(inverse_cell_size_);
  in.value(cells_);
  in.value(grid_ready_);
  in.value(history_saved_);
  in.array(cell_start_);
  in.array(cell_spheres_);
  in.array(sphere_cell_);
  in.value(rebuilds_since_reorder_);
  in.value(wall_displacement_since_build_);
  in.array(pair_start_);
  in.array(pair_b_);
  in.array(pair_a_);
  in.array(pair_history_);
  in.array(pair_load_);
  in.array(reverse_start_);
  in.array(reverse_pair_);
  in.array(pair_group_of_);
  in.array(pair_group_start_);
  in.array(pair_group_members_);
  in.array(pair_touch_normal_);
  in.array(body_wall_start_);
  in.array(body_wall_sphere_);
  in.array(body_wall_normal_);
  in.array(saved_start_);
  in.array(saved_partner_);
  in.array(saved_history_);
  in.array(cell_triangle_start_);
  in.array(cell_triangles_);
  in.value(walls_binned_);
  in.array(binned_wall_revision_);
  in.array(wall_enabled_at_build_);
  in.array(candidate_start_);
  in.array(candidate_element_);

  in.section("dem wall loads");
  in.array(wall_impulse_);
  in.array(wall_force_);
  in.value(impulse_window_s_);
  in.value(stats_);
  in.expect(wall_impulse_.size() == num_wall_elements() && wall_force_.size() == num_wall_elements(),
            "the wall loads are for another number of wall elements");
}

}  // namespace silo::dem
