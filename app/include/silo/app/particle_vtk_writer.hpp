// Particle snapshots for ParaView: one VTK XML PolyData file (.vtp) per snapshot and a ParaView
// collection (.pvd) that lists them with their times.
//
//   DIR/particles.pvd            open this one in ParaView: it has the time steps
//   DIR/particles_000000.vtp     one vertex per sphere, with the point-data arrays
//   DIR/particles_000001.vtp       radius_m, diameter_m, velocity_m_s (3), speed_m_s,
//   ...                            body_id (UInt64), material (Int32)
//
// To draw the beans: Glyph filter, Glyph Type "Sphere", Scale Array "diameter_m", Scale Factor 1
// (the default sphere source has diameter 1). The spheres of one clump share a body_id.
//
// The .pvd is rewritten after every snapshot (through a temporary file and a rename), and every
// .vtp is complete before it is listed, so an interrupted run still leaves a readable series.
// VTK is used by the implementation only.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace silo::app {

struct ParticleSnapshot {  // one sphere per entry; a clump contributes all its spheres
  double time_s = 0;
  std::vector<std::array<double, 3>> position_m;  // sphere centres
  std::vector<double> radius_m;
  std::vector<std::array<double, 3>> velocity_m_s;  // velocity of the sphere centre
  std::vector<std::uint64_t> body_id;               // global id of the body (clump) it belongs to
  std::vector<int> material;                        // particle type / material index
};

class ParticleVtkWriter {
public:
  /// Creates `directory` (and parents) if missing. `basename` names the files: letters, digits,
  /// '_', '-' and '.' only (std::invalid_argument otherwise).
  explicit ParticleVtkWriter(std::filesystem::path directory, std::string basename = "particles");

  ParticleVtkWriter(ParticleVtkWriter&&) noexcept = default;
  ParticleVtkWriter& operator=(ParticleVtkWriter&&) noexcept = default;
  ParticleVtkWriter(const ParticleVtkWriter&) = delete;  // two writers would fight over the .pvd
  ParticleVtkWriter& operator=(const ParticleVtkWriter&) = delete;

  /// Writes DIR/BASENAME_NNNNNN.vtp (NNNNNN = snapshots_written() before the call) and rewrites
  /// DIR/BASENAME.pvd. Throws std::invalid_argument when the arrays differ in length from
  /// position_m, or time_s is not finite or not later than the previous snapshot's;
  /// std::runtime_error when a file cannot be written.
  void write(const ParticleSnapshot& snapshot);

  std::size_t snapshots_written() const { return entries_.size(); }

  struct Entry {
    double time_s;
    std::string file;  // relative to the directory, as the .pvd lists it
  };
  /// The snapshots listed in the collection so far.
  const std::vector<Entry>& entries() const { return entries_; }
  /// Continues the series of an interrupted run that had listed `entries` (a resumed run): the
  /// next snapshot gets the index after theirs. Throws std::logic_error once this writer has
  /// written a snapshot itself.
  void resume_after(std::vector<Entry> entries);
  const std::filesystem::path& directory() const { return directory_; }
  std::filesystem::path collection_file() const;  ///< DIR/BASENAME.pvd

private:
  void write_collection() const;

  std::filesystem::path directory_;
  std::string basename_;
  std::vector<Entry> entries_;
};

}  // namespace silo::app
