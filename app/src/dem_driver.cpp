#include "silo/app/dem_driver.hpp"

#include "silo/app/csv_writer.hpp"
#include "silo/app/manifest.hpp"
#include "silo/app/output_directory.hpp"
#include "silo/app/particle_vtk_writer.hpp"
#include "silo/app/stop_signal.hpp"
#include "silo/app/version.hpp"
#include "silo/dem/checkpoint.hpp"
#include "silo/dem/instruments.hpp"
#include "silo/dem/surface_triangulation.hpp"
#include "silo/geometry/wall_mesh.hpp"

#include <fcntl.h>
#include <omp.h>
#include <sys/file.h>
#include <unistd.h>

#include <signal.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

namespace silo::app {

dem::SurfaceTriangulation wall_surface(const CaseParameters& params) {
  const geometry::SiloGeometry geo = silo_geometry(params);
  dem::SurfaceTriangulation surface;
  if (params.geometry.wall_mesh == "generated") {
    geometry::WallMeshResolution resolution;
    resolution.circumferential_segments = params.geometry.circumferential_segments;
    surface = geometry::generate_wall_mesh(geo, resolution);
  } else {
    surface = dem::read_wall_surface(params.geometry.wall_mesh, params.geometry.wall_mesh_length_unit_m);
  }
  const std::size_t misplaced = geometry::assign_wall_regions(surface, geo);
  if (misplaced > 0)
    std::cerr << "silo: warning: " << misplaced
              << " triangles of the wall mesh lie, by the Geometry section, "
              << "in the other region than their tag\n";
  return surface;
}

SiloDemModel build_silo_dem_model(const CaseParameters& params) {
  SiloDemModel model;
  model.geometry = silo_geometry(params);
  model.bean_diameter_m =
      params.bean.shape == "clump"
          ? std::cbrt(params.bean.length_m * params.bean.width_m * params.bean.thickness_m)
          : params.bean.diameter_m;
  const auto& geo = model.geometry;
  const auto& bean = params.bean;

  // The wall surface first: a bad mesh must fail before anything is written.
  const dem::SurfaceTriangulation silo_wall_surface = wall_surface(params);

  dem::SimulationSettings settings;
  settings.time_step_s = params.integration.time_step_s;
  settings.gravity_m_s2 = dem::Vec3(0.0, 0.0, -params.integration.gravity_m_s2);
  settings.rolling_resistance = dem::rolling_model_from_string(params.contact_model.rolling_resistance);
  settings.rolling_damping_ratio = params.contact_model.rolling_damping_ratio;
  settings.wall_compliance_m_per_N = params.wall_material.contact_compliance_m_per_N;
  const double r_box = geo.barrel_radius_m() + 0.02;
  const double removal_z = -0.1;
  settings.domain_min_m = dem::Vec3(-r_box, -r_box, removal_z - 0.02);
  settings.domain_max_m = dem::Vec3(r_box, r_box, geo.top_z_m() + 0.1);

  // Stiffness reduction: an explicit, logged choice (REFERENCE.md: flow rates agree within 1 %).
  double youngs = bean.youngs_modulus_Pa;
  if (params.integration.reduced_youngs_modulus_Pa > 0.0) {
    youngs = params.integration.reduced_youngs_modulus_Pa;
    std::ostringstream note;
    note << "stiffness reduction: bean Young's modulus " << youngs << " Pa instead of the measured "
         << bean.youngs_modulus_Pa << " Pa (factor " << bean.youngs_modulus_Pa / youngs << ")";
    model.stiffness_note = note.str();
  } else {
    model.stiffness_note = "no stiffness reduction: measured Young's modulus";
  }
  settings.skin_m = params.integration.skin_fraction *
                    (bean.shape == "clump" ? std::sqrt(bean.width_m * bean.thickness_m) : bean.diameter_m);
  model.simulation = std::make_unique<dem::Simulation>(settings);
  dem::Simulation& sim = *model.simulation;
  sim.set_logger([](const std::string& line) { std::cerr << "silo: " << line << "\n"; });

  std::ostringstream bean_name;
  bean_name << "soybean " << bean.moisture_content_pct << " %";
  const int m_bean = sim.add_material({bean_name.str(), bean.density_kg_m3, youngs, bean.poisson_ratio});
  const auto& wm = params.wall_material;
  const int m_wall =
      sim.add_material({"acrylic wall", wm.density_kg_m3, wm.youngs_modulus_Pa, wm.poisson_ratio});
  dem::InteractionProperties bean_bean{params.particle_particle.restitution,
                                       params.particle_particle.friction,
                                       params.particle_particle.rolling_friction};
  bean_bean.liquid_bridge_volume_m3 = params.particle_particle.liquid_bridge_volume_m3;
  bean_bean.surface_tension_N_m = params.particle_particle.surface_tension_N_m;
  bean_bean.contact_angle_rad = params.particle_particle.contact_angle_deg * dem::pi / 180.0;
  sim.set_interaction(m_bean, m_bean, bean_bean);
  sim.set_interaction(m_bean, m_wall,
                      {params.particle_wall.restitution, params.particle_wall.friction,
                       params.particle_wall.rolling_friction});

  // The bean at size factor f (every dimension scaled): the size distribution's classes.
  const auto bean_at = [&](double f) {
    return bean.shape == "clump"
               ? dem::make_three_sphere_bean(f * bean.length_m, f * bean.width_m, f * bean.thickness_m,
                                             bean.density_kg_m3, m_bean)
               : dem::make_sphere_shape(f * bean.diameter_m, bean.density_kg_m3, m_bean, "soybean");
  };
  // (no spread: one class of factor 1, the bean itself; the middle class is the mean-size bean)
  const std::vector<double> factors =
      dem::size_class_factors(bean.size_spread, bean.size_spread > 0.0 ? 5 : 1);
  for (const double f : factors) model.bean_shapes.push_back(sim.add_shape(bean_at(f)));
  model.bean_shape = model.bean_shapes[model.bean_shapes.size() / 2];
  model.silo_wall = sim.add_wall(dem::TriangleMeshWall("silo wall", silo_wall_surface, m_wall));
  model.gate_wall =
      sim.add_wall(dem::TriangleMeshWall("gate", geometry::generate_gate_mesh(geo, 0.0), m_wall));

  // The procedure.
  const auto& proc = params.procedure;
  auto& p = model.procedure;
  double bounding = 0.0;  // the largest class's
  for (const int k : model.bean_shapes) bounding = std::max(bounding, sim.shape(k).bounding_radius_m);
  p.fill.region.radius_m = std::max(0.0, geo.barrel_radius_m() - bounding - 0.001);
  p.fill.region.z_min_m = geo.top_z_m() + bounding;
  p.fill.region.z_max_m = geo.top_z_m() + bounding + 0.05;
  p.fill.rate_per_s = proc.insertion_rate_per_s;
  p.fill.target_count = proc.fill_count;
  p.fill.target_mass_kg = proc.fill_mass_kg;
  p.fill.seed = params.run.seed;
  p.fill.initial_velocity_m_s = dem::Vec3(0.0, 0.0, -1.0);
  p.settle_kinetic_energy_J = proc.settle_kinetic_energy_J;
  p.max_settle_time_s = proc.max_settle_time_s;
  p.rest_time_s = proc.rest_time_s;
  p.gate = proc.gate == "vanish" ? dem::GateOpening::vanish : dem::GateOpening::slide;
  p.gate_speed_m_s = proc.gate_speed_m_s;
  p.gate_travel_m = gate_travel_m(geo);
  p.removal_z_m = removal_z;
  p.max_discharge_time_s = proc.max_discharge_time_s;
  p.jam_time_s = proc.jam_time_s;
  p.empty_fraction = proc.empty_fraction;
  p.jam_residue_fraction = proc.jam_residue_fraction;
  p.load_cell_interval_s = params.output.load_cell_interval_s;
  p.snapshot_interval_s = params.output.snapshot_interval_s;
  p.progress_interval_s = params.run.progress_interval_s;
  return model;
}

namespace {

ParticleSnapshot snapshot_of(const dem::Simulation& sim) {
  ParticleSnapshot snap;
  snap.time_s = sim.time_s();
  const std::size_t n = sim.num_spheres();
  snap.position_m.resize(n);
  snap.velocity_m_s.resize(n);
  snap.radius_m.resize(n);
  snap.body_id.resize(n);
  snap.material.resize(n);
  for (std::size_t s = 0; s < n; ++s) {
    const auto& x = sim.sphere_position(s);
    const auto& v = sim.sphere_velocity(s);
    snap.position_m[s] = {x.x(), x.y(), x.z()};
    snap.velocity_m_s[s] = {v.x(), v.y(), v.z()};
    snap.radius_m[s] = sim.sphere_radius(s);
    snap.body_id[s] = sim.body_id(sim.sphere_body(s));
    snap.material[s] = sim.sphere_material(s);
  }
  return snap;
}

/// The wall elements the wall loads refer to: every triangle of every mesh wall, then the planes.
void write_wall_elements(const dem::Simulation& sim, const std::filesystem::path& file) {
  CsvWriter out(file,
                {"element_1", "wall_1", "centroid_x_m", "centroid_y_m", "centroid_z_m", "normal_x_1",
                 "normal_y_1", "normal_z_1", "area_m2", "region_1"},
                {"Wall elements: element = row of wall_loads.csv; wall = index of the mesh wall (see the "
                 "startup report),",
                 "-1 for a plane; the normal points towards the particles; region 0 = barrel, 1 = hopper,",
                 "-1 = not the silo wall (the gate)."});
  for (int w = 0; w < static_cast<int>(sim.num_walls()); ++w) {
    const dem::TriangleMeshWall& wall = sim.wall(w);
    for (std::size_t t = 0; t < wall.num_triangles(); ++t) {
      const dem::Vec3 c = wall.centroid(t), n = wall.face_normal(t);
      out.add_row({static_cast<double>(sim.wall_element(w, t)), static_cast<double>(w), c.x(), c.y(), c.z(),
                   n.x(), n.y(), n.z(), wall.area(t), static_cast<double>(wall.region(t))});
    }
  }
  out.close();
}

}  // namespace

namespace {

// Ctrl-C, SIGTERM (a batch system's time limit) or SIGHUP (a closed terminal) during a run: the run
// writes a checkpoint at the end of the step and stops; a second signal, a second or more after the
// first, ends it at once (one that comes sooner repeats the first: stop_signal.hpp).
volatile std::sig_atomic_t stop_signal = 0;
StopSignalClock first_stop_signal_ns{0};

extern "C" void on_stop_signal(int signal_number) {
  if (!stop_signal_is_new_request(first_stop_signal_ns)) return;
  if (stop_signal != 0) {
    std::signal(signal_number, SIG_DFL);  // async-signal-safe: the default action ends the process
    std::raise(signal_number);
    return;
  }
  stop_signal = signal_number;
}

/// Installs the handlers for the lifetime of the run and puts the old ones back after it.
class StopSignalGuard {
public:
  StopSignalGuard() {
    stop_signal = 0;
    first_stop_signal_ns = 0;
    struct sigaction action = {};
    action.sa_handler = on_stop_signal;
    sigemptyset(&action.sa_mask);  // one handler at a time: a SIGINT does not interrupt a SIGTERM's
    for (int k = 0; k < 3; ++k) sigaddset(&action.sa_mask, signals_[k]);
    action.sa_flags = SA_RESTART;  // the writes in progress go on
    for (int k = 0; k < 3; ++k) sigaction(signals_[k], &action, &old_[k]);
  }
  ~StopSignalGuard() {
    for (int k = 0; k < 3; ++k) sigaction(signals_[k], &old_[k], nullptr);
  }
  StopSignalGuard(const StopSignalGuard&) = delete;
  StopSignalGuard& operator=(const StopSignalGuard&) = delete;

private:
  static constexpr int signals_[3] = {SIGINT, SIGTERM, SIGHUP};
  struct sigaction old_[3] = {};
};

/// A line of /proc/self/status ("VmRSS", "VmHWM") in bytes; -1 where the system has none.
double process_memory_B(const std::string& field) {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind(field + ":", 0) == 0) {
      std::istringstream in(line.substr(field.size() + 1));
      double kib = -1.0;
      in >> kib;
      return kib >= 0.0 ? 1024.0 * kib : -1.0;
    }
  }
  return -1.0;
}

/// Pushes a file's (or a folder's) data from the page cache to the disk: a checkpoint is only as
/// good as the bytes of the series it refers to, after a power cut too.
void sync_to_disk(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

/// One run per output folder at a time: a second `silo dem` on the folder (a resume started while
/// the run goes on) would write into the same series. Held until the process ends.
class OutputFolderLock {
public:
  explicit OutputFolderLock(const std::filesystem::path& file) : file_(file) {
    fd_ = ::open(file.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
    if (fd_ < 0) throw OutputDirectoryError("cannot create " + file.string());
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      throw OutputDirectoryError("another silo run is writing into " +
                                 file.parent_path().parent_path().string() + " (it holds " + file.string() +
                                 "); wait for it or stop it first");
    }
  }
  ~OutputFolderLock() {
    std::error_code ignored;
    std::filesystem::remove(file_, ignored);
    ::close(fd_);
  }
  OutputFolderLock(const OutputFolderLock&) = delete;
  OutputFolderLock& operator=(const OutputFolderLock&) = delete;

private:
  std::filesystem::path file_;
  int fd_ = -1;
};

/// The first entry where two decks differ: its "Section/Entry" path and how it differs.
std::pair<std::string, std::string> first_difference(const nlohmann::json& checkpoint,
                                                     const nlohmann::json& deck,
                                                     const std::string& path = "") {
  if (checkpoint.is_object() && deck.is_object()) {
    for (const auto& [key, value] : checkpoint.items()) {
      const std::string here = path.empty() ? key : path + "/" + key;
      if (!deck.contains(key)) return {here, "the run's deck has it, this one does not"};
      auto d = first_difference(value, deck.at(key), here);
      if (!d.first.empty()) return d;
    }
    for (const auto& [key, value] : deck.items())
      if (!checkpoint.contains(key))
        return {path.empty() ? key : path + "/" + key, "the run's deck does not have it"};
    return {};
  }
  if (checkpoint != deck)
    return {path, "the run started with " + checkpoint.dump() + ", this deck has " + deck.dump()};
  return {};
}

}  // namespace

std::string deck_difference(const nlohmann::json& run_parameters, const nlohmann::json& deck) {
  const auto [entry, how] =
      first_difference(nlohmann::json::parse(results_relevant_parameters(run_parameters)),
                       nlohmann::json::parse(results_relevant_parameters(deck)));
  return entry.empty() ? std::string() : entry + ": " + how;
}

std::string dem_checkpoint_engine(const std::filesystem::path& checkpoint_file) {
  std::ifstream in(checkpoint_file, std::ios::binary);
  if (!in) throw dem::CheckpointError("cannot read " + checkpoint_file.string());
  dem::CheckpointReader reader(in, checkpoint_file.string());
  reader.section("silo dem driver");  // written first by run_dem_case, before the engine's state
  return reader.text();
}

std::string results_relevant_parameters(const nlohmann::json& as_parsed) {
  nlohmann::json p = as_parsed;
  if (p.contains("Run")) {
    p["Run"].erase("Threads");
    p["Run"].erase("Progress interval");
  }
  if (p.contains("Output")) p["Output"].erase("Checkpoint interval");
  return p.dump();
}

int run_dem_case(const CaseParameters& params, const DemRunOptions& options) {
  if (params.run.threads > 0) omp_set_num_threads(static_cast<int>(params.run.threads));
  SiloDemModel model = build_silo_dem_model(params);  // input errors surface here, nothing written yet
  dem::Simulation& sim = *model.simulation;
  const geometry::SiloGeometry& geo = model.geometry;

  const auto& out = options.output_directory;
  const std::filesystem::path dem_dir = out / "dem";
  const std::filesystem::path checkpoint_file = dem_dir / "checkpoint.bin";

  // Wall sensors A-E: the silo wall's triangles whose centroid lies on each sensor's patch.
  std::vector<dem::WallPatchGauge> gauges;
  {
    const dem::TriangleMeshWall& wall = sim.wall(model.silo_wall);
    for (const geometry::WallSensor& sensor : geometry::default_sensors(geo)) {
      std::vector<std::size_t> triangles;
      for (std::size_t t = 0; t < wall.num_triangles(); ++t)
        if (geometry::sensor_contains(geo, sensor, wall.centroid(t))) triangles.push_back(t);
      if (triangles.empty())
        throw std::runtime_error("sensor " + sensor.name +
                                 ": no wall triangle on its patch (mesh too coarse)");
      gauges.emplace_back(sensor.name, sim, model.silo_wall, std::move(triangles));
    }
  }
  // The settled bed, as the wall model's static load case needs it: the wall loads averaged over
  // the rest (after settling, before the gate opens), by bands of height, and the global balance of
  // the walls' vertical force against the charge's weight over the same span.
  std::vector<double> band_edges;
  {
    const double band = params.output.profile_band_height_m;
    const auto split = [&](double z0, double z1, bool last) {
      const int n = std::max(1, static_cast<int>(std::ceil((z1 - z0) / band - 1e-9)));
      for (int k = 0; k < n; ++k) band_edges.push_back(z0 + (z1 - z0) * k / n);
      if (last) band_edges.push_back(z1);
    };
    split(0.0, geo.transition_z_m(), false);
    split(geo.transition_z_m(), geo.top_z_m(), true);
  }
  dem::SiloDischarge procedure(sim, model.procedure, model.bean_shapes, model.gate_wall);

  // A resumed run reads the whole checkpoint (what the output files held, the driver's clocks, the
  // DEM system, the procedure, the instruments) before it touches a file, so that a checkpoint that
  // does not fit fails with the run's files as they were.
  std::ifstream checkpoint_in;
  std::optional<dem::CheckpointReader> resume;
  struct DriverState {
    std::uint64_t mass_bytes = 0, sensor_bytes = 0, wall_load_bytes = 0;
    std::uint64_t mass_rows = 0, sensor_rows = 0, wall_load_rows = 0;
    std::vector<ParticleVtkWriter::Entry> snapshots;
    double next_sensor = 0.0, window_start = 0.0, next_window = 0.0, last_snapshot_time = -1.0;
    double body_steps = 0.0, wall_clock_s = 0.0, rest_start_s = 0.0;
    dem::Vec3 rest_start_impulse = dem::Vec3::Zero();
    std::string rest_record;
    std::uint64_t steps_before = 0, segments = 1;
    bool has_rest_profile = false, has_markers = false;
    std::vector<dem::Vec3> last_impulse;
    std::optional<dem::WallBandProfile> rest_profile;
    std::optional<dem::MarkerLayer> markers;
  } restored;
  if (options.resume) {
    if (std::filesystem::exists(checkpoint_file) && !std::filesystem::exists(dem_dir / "mass.csv.partial") &&
        std::filesystem::exists(dem_dir / "summary.json")) {
      // Killed in the last moments of a finished run, between closing its series and removing
      // the checkpoint: there is nothing left to run.
      std::filesystem::remove(checkpoint_file);
      throw OutputDirectoryError(
          "nothing to resume in " + out.string() +
          ": the run has finished (dem/summary.json); its leftover checkpoint is removed");
    }
    checkpoint_in.open(checkpoint_file, std::ios::binary);
    if (!checkpoint_in)
      throw OutputDirectoryError(
          "cannot resume: no checkpoint " + checkpoint_file.string() +
          " (a run writes one every Output/Checkpoint interval, and when it is stopped)");
    resume.emplace(checkpoint_in, checkpoint_file.string());
    dem::CheckpointReader& in = *resume;
    in.section("silo dem driver");
    const std::string written_by = in.text();
    if (written_by != dem_engine())
      throw std::runtime_error("cannot resume " + out.string() +
                               ": its checkpoint was written by a silo build of DEM engine " + written_by +
                               ", this binary's is " + dem_engine() + " (commit " + git_commit() +
                               "); resume with a build of that engine (another may step differently, "
                               "and the run would be neither)");
    const std::string deck = in.text();
    const std::string here = results_relevant_parameters(params.as_parsed);
    if (deck != here) {
      const auto [entry, how] = first_difference(nlohmann::json::parse(deck), nlohmann::json::parse(here));
      throw InputError(params.source, 0, entry,
                       "differs from the deck the run in " + out.string() + " started with (" + how +
                           "): a run resumes with its own deck");
    }
    in.value(restored.mass_bytes);
    in.value(restored.mass_rows);
    in.value(restored.sensor_bytes);
    in.value(restored.sensor_rows);
    in.value(restored.wall_load_bytes);
    in.value(restored.wall_load_rows);
    const auto n_snapshots = in.value<std::uint64_t>();
    for (std::uint64_t k = 0; k < n_snapshots; ++k) {
      const auto t = in.value<double>();
      restored.snapshots.push_back({t, in.text()});
    }
    in.value(restored.next_sensor);
    in.value(restored.window_start);
    in.value(restored.next_window);
    in.value(restored.last_snapshot_time);
    in.value(restored.body_steps);
    in.value(restored.wall_clock_s);
    in.value(restored.rest_start_s);
    in.value(restored.rest_start_impulse);
    restored.rest_record = in.text();
    in.value(restored.steps_before);
    in.value(restored.segments);
    in.value(restored.has_rest_profile);
    in.value(restored.has_markers);
    ++restored.segments;
    sim.load_state(in);
    procedure.load_state(in);
    in.section("silo dem instruments");
    in.array(restored.last_impulse);
    in.expect(restored.last_impulse.size() == sim.num_wall_elements(), "the wall loads cover another wall");
    for (auto& g : gauges) g.load_state(in);
    if (restored.has_rest_profile) {
      restored.rest_profile.emplace(sim, model.silo_wall, band_edges);
      restored.rest_profile->load_state(in);
    }
    if (restored.has_markers) restored.markers.emplace(dem::MarkerLayer::load(in));
    in.finish();
    checkpoint_in.close();
  } else {
    prepare_output_directory(out, options.force);
  }
  std::filesystem::create_directories(dem_dir);
  const OutputFolderLock lock(dem_dir / "run.lock");
  if (!resume) {
    // A checkpoint of an earlier run in a folder reused with --force belongs to that run, and so
    // do its summary (which would call this run finished while it is stopped) and its series (which
    // would sit beside this run's FILE.partial until it finishes).
    for (const char* stale : {"checkpoint.bin", "checkpoint.bin.partial", "summary.json", "mass.csv",
                              "wall_sensors.csv", "wall_loads.csv", "rest_wall_profile.csv"}) {
      if (std::filesystem::remove(dem_dir / stale))
        std::cerr << "silo: removed the earlier run's dem/" << stale << " (--force)\n";
    }
  }
  RunManifest manifest(options.command_line);
  manifest.set("case_file", params.source);
  manifest.set("parameters", params.as_parsed);
  manifest.set("seed", params.run.seed);
  manifest.set("threads", omp_get_max_threads());
  manifest.set("stiffness", model.stiffness_note);
  if (resume) manifest.set("run_segments", restored.segments);

  std::cerr << "silo: case " << params.source << "\n";
  std::cerr << "silo: " << model.stiffness_note << "\n";
  std::cerr << "silo: " << omp_get_max_threads() << " threads, seed " << params.run.seed << "\n";

  const std::vector<std::string> mass_columns{"time_s", "discharged_kg"};
  CsvWriter load_cell =
      resume ? CsvWriter::resume(dem_dir / "mass.csv", mass_columns, restored.mass_bytes, restored.mass_rows)
             : CsvWriter(dem_dir / "mass.csv", mass_columns,
                         {"Load cell: mass of beans that have passed below the orifice plane,",
                          "against time since the gate opened. Case: " + params.source});
  std::unique_ptr<ParticleVtkWriter> vtk;
  if (params.output.snapshot_interval_s > 0.0) {
    std::filesystem::create_directories(dem_dir / "particles");
    vtk = std::make_unique<ParticleVtkWriter>(dem_dir / "particles", "particles");
    if (resume) vtk->resume_after(restored.snapshots);
  }

  std::vector<std::string> sensor_columns{"time_s"};
  for (const auto& g : gauges) sensor_columns.push_back(g.name() + "_Pa");
  for (const auto& g : gauges) sensor_columns.push_back(g.name() + "_shear_Pa");
  std::ostringstream sensor_note;
  sensor_note << "Wall sensors: mean normal and tangential traction of the beans on each patch over the "
              << params.output.sensor_interval_s
              << " s before each time (simulated time since the run started);";
  std::vector<std::string> sensor_comments{sensor_note.str()};
  for (const auto& g : gauges) {
    std::ostringstream c;
    c << g.name() << ": " << g.triangles().size() << " wall triangles, " << g.area_m2() << " m2";
    sensor_comments.push_back(c.str());
  }
  CsvWriter sensors = resume ? CsvWriter::resume(dem_dir / "wall_sensors.csv", sensor_columns,
                                                 restored.sensor_bytes, restored.sensor_rows)
                             : CsvWriter(dem_dir / "wall_sensors.csv", sensor_columns, sensor_comments);
  {
    // Which wall elements (wall_elements.csv) each sensor reads: A = 0 .. E = 4.
    CsvWriter patches(dem_dir / "sensor_elements.csv", {"sensor_1", "element_1"},
                      {"The wall elements on each sensor patch, sensor 0 = A .. 4 = E."});
    for (std::size_t k = 0; k < gauges.size(); ++k)
      for (const std::size_t t : gauges[k].triangles())
        patches.add_row({static_cast<double>(k), static_cast<double>(sim.wall_element(gauges[k].wall(), t))});
    patches.close();
  }
  const double sensor_interval = params.output.sensor_interval_s;
  double next_sensor = resume ? restored.next_sensor : sim.time_s() + sensor_interval;

  // Wall loads for the wall model: every element's impulse over consecutive windows, written as
  // differences of the running sums so the windows add up to the total exactly.
  write_wall_elements(sim, dem_dir / "wall_elements.csv");
  const std::vector<std::string> wall_load_columns{"window_start_s", "window_end_s",  "element_1",
                                                   "impulse_x_N_s",  "impulse_y_N_s", "impulse_z_N_s"};
  CsvWriter wall_loads =
      resume ? CsvWriter::resume(dem_dir / "wall_loads.csv", wall_load_columns, restored.wall_load_bytes,
                                 restored.wall_load_rows)
             : CsvWriter(
                   dem_dir / "wall_loads.csv", wall_load_columns,
                   {"Impulse of the beans on each wall element (wall_elements.csv) over consecutive windows",
                    "of simulated time; elements with no contact in a window are left out. The mean",
                    "traction over any union of windows is the summed impulse / (duration * area)."});
  const double window = params.output.wall_load_window_s;
  double window_start = resume ? restored.window_start : sim.time_s();
  double next_window = resume ? restored.next_window : window_start + window;  // a fixed schedule: no drift
  std::vector<dem::Vec3> last_impulse =
      resume ? restored.last_impulse : std::vector<dem::Vec3>(sim.num_wall_elements(), dem::Vec3::Zero());
  const auto flush_window = [&](const dem::Simulation& s) {
    const auto& impulses = s.wall_impulses();
    if (last_impulse.size() < impulses.size()) last_impulse.resize(impulses.size(), dem::Vec3::Zero());
    for (std::size_t e = 0; e < impulses.size(); ++e) {
      const dem::Vec3 delta = impulses[e].impulse_N_s - last_impulse[e];
      last_impulse[e] = impulses[e].impulse_N_s;
      if (delta.squaredNorm() == 0.0) continue;
      wall_loads.add_row({window_start, s.time_s(), static_cast<double>(e), delta.x(), delta.y(), delta.z()});
    }
    window_start = s.time_s();
  };
  std::optional<dem::WallBandProfile> rest_profile = std::move(restored.rest_profile);
  dem::Vec3 rest_start_impulse = restored.rest_start_impulse;
  double rest_start_s = restored.rest_start_s;
  const auto total_wall_impulse = [](const dem::Simulation& s) {
    dem::Vec3 sum = dem::Vec3::Zero();
    for (const auto& e : s.wall_impulses()) sum += e.impulse_N_s;
    return sum;
  };
  nlohmann::json rest_record =
      restored.rest_record.empty() ? nlohmann::json() : nlohmann::json::parse(restored.rest_record);
  const auto record_rest = [&](const dem::Simulation& s) {
    const double duration = s.time_s() - rest_start_s;
    const auto bands = rest_profile->read(s);
    CsvWriter profile(
        dem_dir / "rest_wall_profile.csv",
        {"z_bottom_m", "z_top_m", "region_1", "area_m2", "normal_Pa", "shear_down_Pa", "force_z_N"},
        {"Settled wall pressure profile: the beans' mean loads on the silo wall over the rest before the",
         "gate opened, by bands of height; region 0 = barrel, 1 = hopper; normal_Pa = wall pressure,",
         "shear_down_Pa = wall friction along the downward meridian, force_z_N = vertical force (up +)."});
    for (const auto& b : bands) {
      const double region = 0.5 * (b.z_bottom_m + b.z_top_m) < geo.transition_z_m() ? 1.0 : 0.0;
      profile.add_row(
          {b.z_bottom_m, b.z_top_m, region, b.area_m2, b.normal_Pa, b.shear_down_Pa, b.force_z_N});
    }
    profile.close();
    const double surface = dem::bed_surface_height_m(s, 2.0 * model.bean_diameter_m);
    const double volume = geo.inner_volume_below(std::min(surface, geo.top_z_m()));
    const double mass = s.total_mass_kg();
    const double weight = mass * params.integration.gravity_m_s2;
    const dem::Vec3 wall_force = duration > 0.0
                                     ? dem::Vec3((total_wall_impulse(s) - rest_start_impulse) / duration)
                                     : dem::Vec3::Zero();
    rest_record = {
        {"duration_s", duration},
        {"bed_surface_z_m", surface},
        {"bed_surface_note", "mean over cells of 2 bean diameters of the highest bean top"},
        {"bed_mass_kg", mass},
        {"bulk_density_kg_m3", volume > 0.0 ? mass / volume : 0.0},
        {"bed_weight_N", weight},
        {"wall_support_z_N", -wall_force.z()},
        {"wall_support_note", "upward force of all walls and the gate on the beans, mean over the rest"},
        {"profile", "dem/rest_wall_profile.csv"}};
  };

  std::optional<dem::MarkerLayer> markers = std::move(restored.markers);
  dem::SiloDischarge::Observers observers;
  double last_snapshot_time = restored.last_snapshot_time;
  observers.snapshot = [&](const dem::Simulation& s, dem::DischargePhase) {
    if (!vtk || s.time_s() <= last_snapshot_time) return;
    vtk->write(snapshot_of(s));
    last_snapshot_time = s.time_s();
  };
  observers.load_cell = [&](const dem::LoadCellSample& sample) {
    load_cell.add_row({sample.time_s, sample.mass_kg});
    if (markers) markers->update(sim);
  };
  double body_steps = restored.body_steps;
  // Memory per particle: the growth of the resident set from here (the model set up, the walls
  // meshed, no bean yet in a fresh run) to its peak, over the most beans present at once.
  const double resident_at_start_B = process_memory_B("VmRSS");
  std::size_t most_bodies = 0, most_spheres = 0;
  // The resident set at the first step of the discharge: the whole charge in, at rest, before
  // the discharge's series grow (the peak also holds every series recorded in memory until the
  // end, which is not the engine's per-bean footprint).
  double resident_at_open_B = -1.0;
  std::size_t bodies_at_open = 0;
  // And what the engine's own arrays hold then, by structure: the resident growth less the
  // allocator's slack and whatever else grew.
  std::vector<dem::MemoryUse> engine_at_open;
  observers.after_step = [&](const dem::Simulation& s, dem::DischargePhase phase) {
    if (phase == dem::DischargePhase::discharge && resident_at_open_B < 0.0) {
      resident_at_open_B = process_memory_B("VmRSS");
      bodies_at_open = s.num_bodies();
      engine_at_open = s.memory_by_structure();
    }
    body_steps += static_cast<double>(s.num_bodies());
    most_bodies = std::max(most_bodies, s.num_bodies());
    most_spheres = std::max(most_spheres, s.num_spheres());
    if (s.time_s() + 0.5 * s.time_step_s() >= next_sensor) {
      std::vector<double> row{s.time_s()};
      std::vector<double> shear;
      for (auto& g : gauges) {
        const dem::WallPatchGauge::Reading r = g.read(s);
        row.push_back(r.normal_Pa);
        shear.push_back(r.shear_Pa);
      }
      row.insert(row.end(), shear.begin(), shear.end());
      sensors.add_row(row);
      next_sensor += sensor_interval;
    }
    if (s.time_s() + 0.5 * s.time_step_s() >= next_window) {
      flush_window(s);
      next_window += window;
    }
  };
  observers.progress = [](const std::string& line) { std::cerr << "silo: " << line << "\n"; };
  observers.phase_change = [&](const dem::Simulation& s, dem::DischargePhase phase) {
    std::cerr << "silo: t = " << s.time_s() << " s: " << dem::to_string(phase) << "\n";
    if (phase == dem::DischargePhase::settle) std::cerr << s.startup_report() << "\n";
    // The wall-load windows break at the rest and at the opening, so that the wall model's fill
    // and discharge load cases are unions of whole windows; the fixed schedule goes on (its window
    // ends stay on the sensors' sample times).
    if ((phase == dem::DischargePhase::rest || phase == dem::DischargePhase::discharge) &&
        s.time_s() > window_start)
      flush_window(s);
    if (phase == dem::DischargePhase::rest) {
      rest_profile.emplace(s, model.silo_wall, band_edges);
      rest_start_impulse = total_wall_impulse(s);
      rest_start_s = s.time_s();
    }
    if (phase == dem::DischargePhase::discharge) {
      if (rest_profile) record_rest(s);
      // The marker layer: the beans at half the fill height, tagged as the gate opens.
      double top = 0.0;
      for (std::size_t b = 0; b < s.num_bodies(); ++b) top = std::max(top, s.body_position(b).z());
      const double d = model.bean_diameter_m;
      dem::MarkerLayer::Settings m;
      const double z_layer = 0.5 * top;
      m.z_min_m = z_layer - 0.5 * d;
      m.z_max_m = z_layer + 0.5 * d;
      m.wall_radius_m = geo.inner_radius_at(z_layer);
      m.diameter_m = d;
      m.end_z_m = z_layer > geo.transition_z_m() ? geo.transition_z_m() : 0.0;
      markers.emplace(s, m);
    }
  };

  // Checkpoints: the driver's state, the DEM system, the procedure and the instruments, in this
  // order (the order a resumed run reads them in), written through a .partial file and a rename
  // so that the previous checkpoint stays whole until the new one is.
  const auto wall_start = std::chrono::steady_clock::now();
  const auto wall_clock_so_far = [&] {
    return restored.wall_clock_s +
           std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  };
  const std::uint64_t steps_before = resume ? restored.steps_before : sim.steps_done();
  const auto write_checkpoint = [&](const dem::Simulation& s) {
    const auto t0 = std::chrono::steady_clock::now();
    load_cell.flush();
    sensors.flush();
    wall_loads.flush();
    for (const CsvWriter* w : {&load_cell, &sensors, &wall_loads}) sync_to_disk(w->partial_file());
    std::filesystem::path partial = checkpoint_file;
    partial += ".partial";
    {
      std::ofstream file(partial, std::ios::out | std::ios::trunc | std::ios::binary);
      if (!file) throw std::runtime_error("cannot write " + partial.string());
      dem::CheckpointWriter ck(file);
      ck.section("silo dem driver");
      ck.text(dem_engine());  // the engine's identity, not the commit: what a resume must match
      ck.text(results_relevant_parameters(params.as_parsed));
      ck.value(load_cell.bytes_written());
      ck.value(static_cast<std::uint64_t>(load_cell.rows_written()));
      ck.value(sensors.bytes_written());
      ck.value(static_cast<std::uint64_t>(sensors.rows_written()));
      ck.value(wall_loads.bytes_written());
      ck.value(static_cast<std::uint64_t>(wall_loads.rows_written()));
      const std::vector<ParticleVtkWriter::Entry> no_snapshots;
      const auto& snapshots = vtk ? vtk->entries() : no_snapshots;
      ck.value(static_cast<std::uint64_t>(snapshots.size()));
      for (const auto& e : snapshots) {
        ck.value(e.time_s);
        ck.text(e.file);
      }
      ck.value(next_sensor);
      ck.value(window_start);
      ck.value(next_window);
      ck.value(last_snapshot_time);
      ck.value(body_steps);
      ck.value(wall_clock_so_far());
      ck.value(rest_start_s);
      ck.value(rest_start_impulse);
      ck.text(rest_record.is_null() ? std::string() : rest_record.dump());
      ck.value(steps_before);
      ck.value(restored.segments);
      ck.value(rest_profile.has_value());
      ck.value(markers.has_value());
      s.save_state(ck);
      procedure.save_state(ck);
      ck.section("silo dem instruments");
      ck.array(last_impulse);
      for (const auto& g : gauges) g.save_state(ck);
      if (rest_profile) rest_profile->save_state(ck);
      if (markers) markers->save_state(ck);
      ck.finish();
      file.close();
      if (!file) throw std::runtime_error("cannot write " + partial.string());
    }
    sync_to_disk(partial);
    std::filesystem::rename(partial, checkpoint_file);
    sync_to_disk(dem_dir);  // the rename itself
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cerr << "silo: checkpoint at t = " << s.time_s() << " s simulated: " << checkpoint_file.string()
              << " (" << std::filesystem::file_size(checkpoint_file) / 1000000 << " MB, " << took << " s)\n";
  };
  if (resume) {
    std::cerr << "silo: resumed from " << checkpoint_file.string() << " at t = " << sim.time_s()
              << " s simulated, in the " << dem::to_string(procedure.phase()) << " phase\n";
  }

  const StopSignalGuard signal_guard;
  const double checkpoint_interval = params.output.checkpoint_interval_s;
  auto last_checkpoint = std::chrono::steady_clock::now();
  observers.end_of_step = [&](const dem::Simulation& s, dem::DischargePhase) {
    const bool stop_time = options.stop_at_s > 0.0 && s.time_s() + 0.5 * s.time_step_s() >= options.stop_at_s;
    const bool stop = stop_signal != 0 || stop_time;
    bool due = stop;
    if (!due && checkpoint_interval > 0.0) {
      const auto now = std::chrono::steady_clock::now();
      due = std::chrono::duration<double>(now - last_checkpoint).count() >= checkpoint_interval;
    }
    if (!due) return false;
    write_checkpoint(s);
    last_checkpoint = std::chrono::steady_clock::now();
    return stop;
  };
  std::cerr << sim.startup_report() << "\n";

  const dem::SiloDischargeResult result = procedure.run(observers);
  const double wall_s = wall_clock_so_far();
  if (result.interrupted) {
    // The series stay FILE.partial: they go on when the run is resumed.
    load_cell.abandon();
    sensors.abandon();
    wall_loads.abandon();
    const std::string how = stop_signal != 0 ? "stopped by signal " + std::to_string(stop_signal)
                                             : "stopped at the requested time";
    manifest.set("interrupted", how + " at t = " + std::to_string(sim.time_s()) +
                                    " s simulated; resume with --resume (dem/checkpoint.bin)");
    manifest.finish(out / "manifest.json");
    std::cout << "silo dem: " << how << " at t = " << sim.time_s() << " s simulated, in the "
              << dem::to_string(procedure.phase()) << " phase; checkpoint " << checkpoint_file.string()
              << "\n";
    const auto quoted = [](const std::string& text) {
      return text.find_first_of(" \t'\"\\$") == std::string::npos ? text : "'" + text + "'";
    };
    std::cout << "  continue with: silo dem "
              << (options.case_file.empty() ? "" : quoted(options.case_file) + " ") << "--out "
              << quoted(out.string())
              << (options.seed_override > 0 ? " --seed " + std::to_string(options.seed_override) : "")
              << " --resume\n";
    if (stop_signal != 0) {
      // Die of the signal, as the caller expects of a process it signalled (a shell loop stops).
      std::cout.flush();
      std::cerr.flush();
      const int signal_number = stop_signal;
      std::signal(signal_number, SIG_DFL);
      std::raise(signal_number);
      return 128 + signal_number;
    }
    return 0;
  }
  if (sim.time_s() > window_start) flush_window(sim);
  load_cell.close();
  sensors.close();
  wall_loads.close();
  const dem::MarkerLayer::Result marker = markers ? markers->result() : dem::MarkerLayer::Result{};

  const std::uint64_t steps = sim.steps_done() - steps_before;
  nlohmann::json summary;
  summary["flow_rate_kg_s"] = result.flow_rate_kg_s;
  summary["flow_rate_window"] = "least-squares slope over 20-80 % of the discharged mass";
  summary["discharge_time_s"] = result.discharge_time_s;
  summary["mfi"] = marker.mfi();
  summary["mfi_v_wall_m_s"] = marker.v_wall_m_s;
  summary["mfi_v_center_m_s"] = marker.v_center_m_s;
  summary["mfi_n_wall"] = marker.n_wall;
  summary["mfi_n_center"] = marker.n_center;
  // (NaN, written as null, below two markers in a class; the error also where v_center is not positive)
  summary["mfi_v_wall_sd_m_s"] = marker.v_wall_sd_m_s;
  summary["mfi_v_center_sd_m_s"] = marker.v_center_sd_m_s;
  summary["mfi_standard_error"] = marker.mfi_standard_error();
  summary["mfi_window_s"] = marker.window_s;
  summary["mfi_window_closed"] = marker.window_closed;
  summary["jammed"] = result.jammed;
  summary["n_particles"] = result.charged_count;
  summary["charged_mass_kg"] = result.charge_kg;
  summary["remaining_mass_kg"] = result.remaining_kg;
  summary["discharged_count"] = result.discharged_count;
  summary["remaining_count"] = result.remaining_count;
  summary["simulated_time_s"] = sim.time_s();
  summary["particle_steps_per_s"] = wall_s > 0.0 ? body_steps / wall_s : 0.0;
  summary["particle_steps_note"] =
      "sum over the steps of the beans in the system / wall-clock of the procedure";
  summary["bodies_inserted"] = result.bodies_inserted;
  summary["charge_kg"] = result.charge_kg;
  summary["settled"] = result.settled;
  summary["fill_end_s"] = result.fill_end_s;
  summary["settle_end_s"] = result.settle_end_s;
  summary["open_time_s"] = result.open_time_s;
  summary["end_time_s"] = result.end_time_s;
  summary["jammed"] = result.jammed;
  summary["emptied"] = result.emptied;
  summary["stopped_with_residue"] = result.stopped_with_residue;
  summary["discharged_kg"] = result.discharged_kg;
  summary["steps"] = steps;
  summary["wall_clock_s"] = wall_s;
  summary["run_segments"] = restored.segments;
  const auto& stats = sim.neighbor_statistics();
  if (!rest_record.is_null()) summary["rest"] = rest_record;
  summary["neighbor_list_rebuilds"] = stats.rebuilds;
  {
    const double peak_B = process_memory_B("VmHWM");
    nlohmann::json memory;
    memory["resident_at_start_B"] = resident_at_start_B;
    memory["peak_resident_B"] = peak_B;
    memory["most_bodies"] = most_bodies;
    memory["most_spheres"] = most_spheres;
    const bool known = peak_B > 0.0 && resident_at_start_B > 0.0 && most_bodies > 0;
    memory["per_particle_B"] =
        known ? nlohmann::json((peak_B - resident_at_start_B) / static_cast<double>(most_bodies))
              : nlohmann::json();
    memory["resident_at_open_B"] =
        resident_at_open_B > 0.0 ? nlohmann::json(resident_at_open_B) : nlohmann::json();
    memory["bodies_at_open"] = bodies_at_open;
    const bool known_at_open = resident_at_open_B > 0.0 && resident_at_start_B > 0.0 && bodies_at_open > 0;
    memory["per_particle_at_open_B"] =
        known_at_open
            ? nlohmann::json((resident_at_open_B - resident_at_start_B) / static_cast<double>(bodies_at_open))
            : nlohmann::json();
    if (!engine_at_open.empty() && bodies_at_open > 0) {
      nlohmann::json by_structure = nlohmann::json::object();
      std::size_t total = 0;
      for (const auto& m : engine_at_open) {
        by_structure[m.structure] = m.bytes;
        total += m.bytes;
      }
      memory["engine_arrays_at_open_B"] = by_structure;
      memory["engine_arrays_per_particle_at_open_B"] =
          static_cast<double>(total) / static_cast<double>(bodies_at_open);
    }
    memory["note"] =
        std::string("peak resident set (VmHWM) less the resident set before the first step of ") +
        (resume ? "this run segment (resumed: the state was already loaded, so the growth is a lower bound)"
                : "the run (model and walls set up, no bean yet)") +
        ", over the most beans present at once";
    summary["memory"] = memory;
  }
  summary["dropped_wall_contacts"] = stats.dropped_wall_contacts;
  {
    std::ofstream f(dem_dir / "summary.json");
    f << summary.dump(2) << "\n";
  }
  nlohmann::json outputs = {{"load_cell", "dem/mass.csv"},
                            {"summary", "dem/summary.json"},
                            {"wall_sensors", "dem/wall_sensors.csv"},
                            {"wall_loads", "dem/wall_loads.csv"},
                            {"wall_elements", "dem/wall_elements.csv"},
                            {"sensor_elements", "dem/sensor_elements.csv"}};
  if (!rest_record.is_null()) outputs["rest_wall_profile"] = "dem/rest_wall_profile.csv";
  if (vtk) outputs["particles"] = "dem/particles/particles.pvd";
  manifest.set("outputs", outputs);
  manifest.set("result", summary);
  manifest.finish(out / "manifest.json");
  // The run is complete: its checkpoint (tens of MB) has nothing left to resume.
  std::error_code no_checkpoint;
  std::filesystem::remove(checkpoint_file, no_checkpoint);

  std::cout << "silo dem: " << result.bodies_inserted << " beans (" << result.charge_kg << " kg), "
            << (result.jammed    ? "JAMMED"
                : result.emptied ? "emptied"
                : result.stopped_with_residue
                    ? "emptied but for a residue of " + std::to_string(result.remaining_count) + " beans,"
                    : "stopped at the time limit")
            << " after " << result.discharge_time_s << " s of discharge, flow rate " << result.flow_rate_kg_s
            << " kg/s\n";
  std::cout << "silo dem: outputs in " << std::filesystem::absolute(out).string() << "\n";
  std::cout << "  manifest.json, dem/summary.json (MFI " << marker.mfi()
            << "), dem/mass.csv, dem/wall_sensors.csv, "
               "dem/wall_loads.csv + dem/wall_elements.csv";
  if (vtk)
    std::cout << ", dem/particles/particles.pvd (" << vtk->snapshots_written()
              << " snapshots, open in ParaView)";
  std::cout << "\n";
  return 0;
}

}  // namespace silo::app
