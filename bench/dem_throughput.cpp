// DEM throughput benchmark: particle-steps per second (bodies x steps / wall-clock seconds) of the
// silo DEM core on the reference 12 % soybean case, for a list of OpenMP thread counts.
//
// Two workloads (bench/README.md explains what each measures and how to read the figures):
//   settled_bed  A bed of single-sphere beans at rest in the reference silo with the gate closed.
//                The bed is built untimed (a loose jittered lattice that falls and settles until
//                the mean kinetic energy is small), then N steps of the settled bed are timed, on a
//                copy of the same settled state for every thread count.
//   silo_run     The reference silo procedure (SiloDischarge: fill by rain, settle, rest, open the
//                sliding gate, discharge), timed as a whole; particle-steps are the sum over the
//                steps of the bodies present. The simulated flow rate and discharge time are
//                printed with the speed, so that a faster run that changed the physics shows.
//
// It prints a table and one machine-readable `key=value` line per measurement (prefix "result:").
// It is a benchmark, not a test: it never fails on a figure. Nothing is cached on disk.
#include "silo/dem/random.hpp"
#include "silo/dem/shape.hpp"
#include "silo/dem/silo_discharge.hpp"
#include "silo/dem/simulation.hpp"
#include "silo/dem/walls.hpp"
#include "silo/geometry/silo_geometry.hpp"
#include "silo/geometry/wall_mesh.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using silo::dem::Simulation;
using silo::dem::Vec3;
namespace dem = silo::dem;
namespace geometry = silo::geometry;

// ---------------------------------------------------------------------------------------------
// The reference case (cases/reference/soy12_d40_reduced.prm and build_silo_dem_model in
// app/src/dem_driver.cpp), written out here because this program must not depend on deal.II's
// parameter reader. Keep in step with the deck.
// ---------------------------------------------------------------------------------------------
struct ReferenceCase {
  // 12 % beans as single spheres.
  double bean_diameter_m = 7.88e-3;
  double bean_density_kg_m3 = 1200.0;
  double bean_youngs_reduced_Pa = 5e7;  // stiffness reduction (measured 2.9329e9 Pa)
  double bean_poisson = 0.138;
  // Acrylic wall (not reduced, as in the driver).
  double wall_density_kg_m3 = 1190.0;
  double wall_youngs_Pa = 3.3e9;
  double wall_poisson = 0.37;
  dem::InteractionProperties particle_particle{0.367, 0.3, 0.05};
  dem::InteractionProperties particle_wall{0.367, 0.267, 0.043};
  double time_step_s = 2e-5;
  double skin_fraction = 0.4;  // of the bean diameter
  unsigned int circumferential_segments = 64;
  // Procedure.
  double insertion_rate_per_s = 3000.0;
  double settle_kinetic_energy_J = 1e-7;  // mean per bean
  double max_settle_time_s = 5.0;
  double rest_time_s = 0.1;
  double gate_speed_m_s = 0.5;
  double max_discharge_time_s = 20.0;
  double jam_time_s = 2.0;
  double load_cell_interval_s = 0.01;
  double removal_z_m = -0.1;
  std::uint64_t seed = 1;
};

/// The 1, 5 and 15 minute load averages (Linux), or "unknown": other work on the machine distorts
/// every figure, and a busy machine ruins the multi-thread ones (spinning OpenMP barriers).
std::string load_average() {
  std::FILE* f = std::fopen("/proc/loadavg", "r");
  if (!f) return "unknown";
  char buf[128] = {0};
  const bool ok = std::fgets(buf, sizeof buf, f) != nullptr;
  std::fclose(f);
  if (!ok) return "unknown";
  std::istringstream in(buf);
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

std::string load_1min() {
  const std::string l = load_average();
  return l.substr(0, l.find(' '));
}

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// A DEM system of the reference silo, walls and gate (closed, at z = 0), no bodies yet.
struct SiloSystem {
  geometry::SiloGeometry geo;
  std::unique_ptr<Simulation> sim;
  int bean_shape = -1;
  int silo_wall = -1;
  int gate_wall = -1;
};

SiloSystem make_silo_system(const ReferenceCase& rc, double domain_top_z_m) {
  SiloSystem s;
  geometry::validate(s.geo);
  const auto& geo = s.geo;
  dem::SimulationSettings settings;
  settings.time_step_s = rc.time_step_s;
  settings.gravity_m_s2 = Vec3(0.0, 0.0, -9.81);
  settings.normal_tangential_law = dem::NormalTangentialLaw::hertz_mindlin;
  settings.rolling_resistance = dem::RollingResistanceModel::constant_torque;  // type A
  const double r_box = geo.barrel_radius_m() + 0.02;
  settings.domain_min_m = Vec3(-r_box, -r_box, rc.removal_z_m - 0.02);
  settings.domain_max_m = Vec3(r_box, r_box, std::max(geo.top_z_m() + 0.1, domain_top_z_m));
  settings.skin_m = rc.skin_fraction * rc.bean_diameter_m;
  s.sim = std::make_unique<Simulation>(settings);
  Simulation& sim = *s.sim;
  sim.set_logger([](const std::string& line) { std::cerr << "dem_throughput: dem: " << line << "\n"; });

  const int m_bean =
      sim.add_material({"soybean 12 %", rc.bean_density_kg_m3, rc.bean_youngs_reduced_Pa, rc.bean_poisson});
  const int m_wall =
      sim.add_material({"acrylic wall", rc.wall_density_kg_m3, rc.wall_youngs_Pa, rc.wall_poisson});
  sim.set_interaction(m_bean, m_bean, rc.particle_particle);
  sim.set_interaction(m_bean, m_wall, rc.particle_wall);
  s.bean_shape =
      sim.add_shape(dem::make_sphere_shape(rc.bean_diameter_m, rc.bean_density_kg_m3, m_bean, "soybean"));
  geometry::WallMeshResolution resolution;
  resolution.circumferential_segments = rc.circumferential_segments;
  s.silo_wall =
      sim.add_wall(dem::TriangleMeshWall("silo wall", geometry::generate_wall_mesh(geo, resolution), m_wall));
  s.gate_wall = sim.add_wall(dem::TriangleMeshWall("gate", geometry::generate_gate_mesh(geo, 0.0), m_wall));
  return s;
}

// ---------------------------------------------------------------------------------------------
// Options
// ---------------------------------------------------------------------------------------------
struct Options {
  std::uint64_t beans = 20000;
  std::uint64_t silo_beans = 5000;
  std::uint64_t steps = 2000;
  std::vector<int> threads{1, 2};
  bool run_bed = true;
  bool run_silo = true;
  bool quick = false;
  int setup_threads = 0;          ///< 0: the largest of `threads`
  double lattice_spacing = 1.1;   ///< bed lattice spacing, in bean diameters
  double lattice_jitter = 0.045;  ///< bed lattice jitter amplitude, in bean diameters
  double skin_fraction = 0.4;     ///< Verlet skin, in bean diameters (the deck's default)
};

const char* usage_text =
    "usage: dem_throughput [options]\n"
    "  Particle-steps per second of the silo DEM on the reference 12 % soybean case\n"
    "  (single spheres d = 7.88 mm, E reduced to 5e7 Pa, dt = 2e-5 s, 40 mm orifice).\n"
    "options:\n"
    "  --beans N          beans in the settled bed (default 20000)\n"
    "  --silo-beans N     beans filled into the silo run (default 5000)\n"
    "  --steps N          timed steps of the settled bed (default 2000)\n"
    "  --threads LIST     OpenMP thread counts, comma-separated (default 1,2)\n"
    "  --workload W       bed | silo | all (default all)\n"
    "  --quick            small sizes for a smoke run (bed 1500 beans, 500 steps; silo 200 beans);\n"
    "                     options given explicitly win over --quick\n"
    "  --setup-threads N  threads for the untimed set-up of the bed (default: the largest of LIST)\n"
    "  --lattice-spacing F, --lattice-jitter F\n"
    "                     the bed's starting lattice, in bean diameters (default 1.1 and 0.045;\n"
    "                     spacing - 2 jitter must exceed 1)\n"
    "  --skin F           the Verlet skin in bean diameters (default 0.4, as LIGGGHTS's deck of\n"
    "                     bench/liggghts); the physics is the same, the work per step is not\n"
    "  --help             this text\n";

[[noreturn]] void usage_error(const std::string& message) {
  std::cerr << "dem_throughput: " << message << " (--help lists the options)\n";
  std::exit(2);
}

std::uint64_t parse_count(const std::string& option, const std::string& text) {
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos) {
    usage_error(option + " needs a positive integer, not '" + text + "'");
  }
  std::uint64_t v = 0;
  try {
    v = std::stoull(text);
  } catch (const std::exception&) {
    usage_error(option + ": '" + text + "' is out of range");
  }
  if (v == 0) usage_error(option + " must be positive");
  return v;
}

/// A finite number, the whole of `text`, or the usage error `refusal`.
double parse_real(const std::string& text, const std::string& refusal) {
  char* end = nullptr;
  const double f = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(f)) usage_error(refusal);
  return f;
}

Options parse_options(int argc, char** argv) {
  Options o;
  bool beans_set = false, silo_set = false, steps_set = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage_error(a + " needs a value");
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      std::cout << usage_text;
      std::exit(0);
    } else if (a == "--beans") {
      o.beans = parse_count(a, value());
      beans_set = true;
    } else if (a == "--silo-beans") {
      o.silo_beans = parse_count(a, value());
      silo_set = true;
    } else if (a == "--steps") {
      o.steps = parse_count(a, value());
      steps_set = true;
    } else if (a == "--threads") {
      const std::string list = value();
      o.threads.clear();
      std::stringstream ss(list);
      std::string item;
      while (std::getline(ss, item, ',')) {
        const std::uint64_t t = parse_count(a, item);
        if (t > 1024) usage_error("--threads: " + item + " threads is too many");
        o.threads.push_back(static_cast<int>(t));
      }
      if (o.threads.empty()) usage_error("--threads needs at least one count");
    } else if (a == "--workload") {
      const std::string w = value();
      if (w == "bed") {
        o.run_bed = true;
        o.run_silo = false;
      } else if (w == "silo") {
        o.run_bed = false;
        o.run_silo = true;
      } else if (w == "all") {
        o.run_bed = o.run_silo = true;
      } else {
        usage_error("--workload must be bed, silo or all, not '" + w + "'");
      }
    } else if (a == "--setup-threads") {
      const std::uint64_t t = parse_count(a, value());
      if (t > 1024) usage_error("--setup-threads: too many");
      o.setup_threads = static_cast<int>(t);
    } else if (a == "--lattice-spacing" || a == "--lattice-jitter") {
      const double f = parse_real(value(), a + " needs a number >= 0");
      if (f < 0.0) usage_error(a + " needs a number >= 0");
      (a == "--lattice-spacing" ? o.lattice_spacing : o.lattice_jitter) = f;
    } else if (a == "--skin") {
      const std::string refusal = "--skin needs a number in (0, 2] (bean diameters)";
      const double f = parse_real(value(), refusal);
      if (!(f > 0.0) || f > 2.0) usage_error(refusal);
      o.skin_fraction = f;
    } else if (a == "--quick") {
      o.quick = true;
    } else {
      usage_error("unknown argument '" + a + "'");
    }
  }
  if (!(o.lattice_spacing - 2.0 * o.lattice_jitter > 1.0)) {
    usage_error("the lattice must not overlap: spacing - 2 jitter must exceed 1 bean diameter");
  }
  if (o.quick) {
    if (!beans_set) o.beans = 1500;
    if (!silo_set) o.silo_beans = 200;
    if (!steps_set) o.steps = 500;
  }
  return o;
}

// ---------------------------------------------------------------------------------------------
// Results
// ---------------------------------------------------------------------------------------------
struct Measurement {
  std::string workload;
  int threads = 1;
  std::uint64_t particles = 0;  ///< bed: beans; silo: beans filled
  std::uint64_t steps = 0;
  double particle_steps = 0.0;  ///< sum over the timed steps of the bodies present
  double wall_s = 0.0;
  std::string extra;  ///< further key=value pairs for the machine-readable line
  std::string note;   ///< free text for the table
  double rate() const { return wall_s > 0.0 ? particle_steps / wall_s : 0.0; }
};

std::string format_g(double v, int precision = 4) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", precision, v);
  return buf;
}

void print_machine_line(const Measurement& m) {
  std::cout << "result: workload=" << m.workload << " threads=" << m.threads << " particles=" << m.particles
            << " steps=" << m.steps << " particle_steps=" << format_g(m.particle_steps, 10)
            << " wall_s=" << format_g(m.wall_s, 6) << " particle_steps_per_s=" << format_g(m.rate(), 6);
  if (!m.extra.empty()) std::cout << " " << m.extra;
  std::cout << " load_1min_after=" << load_1min() << std::endl;
}

// ---------------------------------------------------------------------------------------------
// Workload 1: the settled bed
// ---------------------------------------------------------------------------------------------

/// Lattice positions inside the closed silo, bottom-up, `count` of them: a simple cubic lattice of
/// spacing `spacing` with every coordinate jittered by up to +-jitter (jitter < (spacing - d) / 2,
/// so no two beans overlap), each bean clear of the facetted wall and of the gate. The lattice is
/// loose (packing fraction about 0.39 at 1.1 d) and jittered so that the columns buckle when they
/// land and the bed packs randomly (about 4 bean contacts per bean) rather than as a crystal.
std::vector<Vec3> lattice_in_silo(const geometry::SiloGeometry& geo, unsigned int segments,
                                  std::uint64_t count, double diameter, double spacing, double jitter,
                                  std::uint64_t seed) {
  const double radius = 0.5 * diameter;
  const double clearance = radius + 0.5e-3 + std::sqrt(3.0) * jitter;
  const double apothem = std::cos(dem::pi / static_cast<double>(segments));  // facets lie inside the circle
  const double sin_alpha = std::sin(geo.hopper_angle_to_horizontal_rad());
  const double cot_alpha = 1.0 / std::tan(geo.hopper_angle_to_horizontal_rad());
  // Largest axis distance of a centre at height z: clear of the barrel and of the cone's plane.
  auto max_r = [&](double z) {
    const double barrel = apothem * geo.barrel_radius_m() - clearance;
    const double cone = apothem * (geo.orifice_radius_m() + z * cot_alpha) - clearance / sin_alpha;
    return std::min(barrel, cone);
  };
  const int half = static_cast<int>(std::ceil(geo.barrel_radius_m() / spacing)) + 1;
  std::vector<Vec3> points;
  points.reserve(count);
  dem::RandomStream random(seed, 0x6265640000000000ull);
  for (int k = 0; points.size() < count; ++k) {
    if (k > 100000) throw std::runtime_error("lattice_in_silo: cannot place the beans");
    const double z = clearance + spacing * static_cast<double>(k);
    const double rmax = max_r(z);
    if (rmax <= 0.0) continue;
    for (int j = -half; j <= half && points.size() < count; ++j) {
      for (int i = -half; i <= half && points.size() < count; ++i) {
        const double x = spacing * static_cast<double>(i), y = spacing * static_cast<double>(j);
        if (std::hypot(x, y) > rmax) continue;
        points.emplace_back(x + random.uniform(-jitter, jitter), y + random.uniform(-jitter, jitter),
                            z + random.uniform(-jitter, jitter));
      }
    }
  }
  return points;
}

struct SettledBed {
  SiloSystem system;
  double setup_wall_s = 0.0;
  double settle_time_s = 0.0;  ///< simulated
  double mean_ke_J = 0.0;
  bool settled = false;
  double bed_top_z_m = 0.0;
  std::uint64_t escaped = 0;  ///< beans outside the silo after settling (should be 0)
};

SettledBed build_settled_bed(const ReferenceCase& rc, const Options& o, int setup_threads) {
  const std::uint64_t beans = o.beans;
  SettledBed bed;
  const geometry::SiloGeometry geo;
  const double d = rc.bean_diameter_m;
  const double bean_volume = dem::pi / 6.0 * d * d * d;
  // Capacity of the closed silo at a random loose packing of 0.6: above it, the heap would spill
  // over the open top of the barrel.
  const double capacity = 0.6 * geo.inner_volume_below(geo.top_z_m()) / bean_volume;
  if (static_cast<double>(beans) > capacity) {
    throw std::invalid_argument("--beans " + std::to_string(beans) +
                                " does not fit the reference silo (about " +
                                std::to_string(static_cast<std::uint64_t>(capacity)) + " at most)");
  }
  const double spacing = o.lattice_spacing * d, jitter = o.lattice_jitter * d;
  const std::vector<Vec3> points =
      lattice_in_silo(geo, rc.circumferential_segments, beans, d, spacing, jitter, rc.seed);
  double top = 0.0;
  for (const auto& p : points) top = std::max(top, p.z());

  omp_set_num_threads(setup_threads);
  const double t0 = now_s();
  bed.system = make_silo_system(rc, top + 0.05);
  Simulation& sim = *bed.system.sim;
  for (const auto& p : points) sim.add_body(bed.system.bean_shape, p);

  // Settle: the loose lattice falls onto the gate and packs; stop once the mean kinetic energy per
  // bean is below the procedure's threshold (checked every 5 ms, after at least 0.1 s), or after
  // the procedure's maximum settle time.
  const auto check_every = static_cast<std::uint64_t>(std::llround(0.005 / rc.time_step_s));
  double last_report = now_s();
  while (true) {
    sim.run_steps(check_every);
    bed.mean_ke_J = sim.kinetic_energy_J() / static_cast<double>(sim.num_bodies());
    if (sim.time_s() > 0.1 && bed.mean_ke_J < rc.settle_kinetic_energy_J) {
      bed.settled = true;
      break;
    }
    if (sim.time_s() >= rc.max_settle_time_s) break;
    if (now_s() - last_report > 30.0) {
      std::cerr << "dem_throughput: settling the bed: t = " << format_g(sim.time_s(), 3)
                << " s simulated, mean kinetic energy " << format_g(bed.mean_ke_J, 3) << " J per bean\n";
      last_report = now_s();
    }
  }
  bed.setup_wall_s = now_s() - t0;
  bed.settle_time_s = sim.time_s();
  for (std::size_t b = 0; b < sim.num_bodies(); ++b) {
    const Vec3& x = sim.body_position(b);
    bed.bed_top_z_m = std::max(bed.bed_top_z_m, x.z());
    if (x.z() < 0.0 || std::hypot(x.x(), x.y()) > geo.inner_radius_at(x.z()) + 1e-3) ++bed.escaped;
  }
  return bed;
}

std::vector<Measurement> run_bed(const ReferenceCase& rc, const Options& o) {
  const int setup_threads =
      o.setup_threads > 0 ? o.setup_threads : *std::max_element(o.threads.begin(), o.threads.end());
  std::cout << "\n== settled_bed: " << o.beans << " beans in the reference silo, gate closed ==\n";
  std::cout << "building the bed (untimed): jittered lattice, settle to a mean kinetic energy below "
            << format_g(rc.settle_kinetic_energy_J, 3) << " J per bean, on " << setup_threads
            << (setup_threads == 1 ? " thread" : " threads") << " ..." << std::endl;
  const SettledBed bed = build_settled_bed(rc, o, setup_threads);
  const Simulation& settled = *bed.system.sim;
  const auto& st0 = settled.neighbor_statistics();
  std::cout << "bed built in " << format_g(bed.setup_wall_s, 3)
            << " s wall-clock: " << format_g(bed.settle_time_s, 3) << " s simulated, "
            << (bed.settled ? "settled" : "NOT settled") << " (mean kinetic energy "
            << format_g(bed.mean_ke_J, 3) << " J per bean), top of bed z = " << format_g(bed.bed_top_z_m, 3)
            << " m, " << st0.contacts << " bean-bean contacts, " << st0.wall_contacts << " wall contacts ("
            << format_g(2.0 * static_cast<double>(st0.contacts) / static_cast<double>(settled.num_bodies()),
                        3)
            << " bean contacts per bean)";
  if (bed.escaped > 0) std::cout << ", WARNING: " << bed.escaped << " beans outside the silo";
  std::cout << std::endl;

  // Every thread count steps a copy of the same settled state: the same work, and (the DEM core
  // promises it) bitwise the same result.
  const std::uint64_t warmup = std::min<std::uint64_t>(50, o.steps);
  std::vector<Measurement> out;
  std::vector<Vec3> reference_positions;
  for (const int threads : o.threads) {
    omp_set_num_threads(threads);
    Simulation sim = settled;
    sim.run_steps(warmup);
    const std::uint64_t rebuilds0 = sim.neighbor_statistics().rebuilds;
    const double t0 = now_s();
    sim.run_steps(o.steps);
    const double wall = now_s() - t0;
    const auto& st = sim.neighbor_statistics();

    std::vector<Vec3> positions(sim.num_bodies());
    for (std::size_t b = 0; b < sim.num_bodies(); ++b) positions[b] = sim.body_position(b);
    std::string same = "reference";
    if (reference_positions.empty()) {
      reference_positions = positions;
    } else {
      same = positions == reference_positions ? "yes" : "NO";
    }

    Measurement m;
    m.workload = "settled_bed";
    m.threads = threads;
    m.particles = sim.num_bodies();
    m.steps = o.steps;
    m.particle_steps = static_cast<double>(sim.num_bodies()) * static_cast<double>(o.steps);
    m.wall_s = wall;
    m.extra = "contacts=" + std::to_string(st.contacts) + " pairs=" + std::to_string(st.pairs) +
              " wall_candidates=" + std::to_string(st.wall_candidates) +
              " wall_contacts=" + std::to_string(st.wall_contacts) +
              " rebuilds=" + std::to_string(st.rebuilds - rebuilds0) + " same_state_as_first=" + same +
              " setup_wall_s=" + format_g(bed.setup_wall_s, 4) + " settled=" + (bed.settled ? "yes" : "no");
    m.note = std::to_string(st.contacts) + " contacts, " + std::to_string(st.rebuilds - rebuilds0) +
             " list rebuilds, same state as first: " + same;
    print_machine_line(m);
    out.push_back(m);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Workload 2: the silo run
// ---------------------------------------------------------------------------------------------
std::vector<Measurement> run_silo(const ReferenceCase& rc, const Options& o) {
  std::cout << "\n== silo_run: reference silo (40 mm orifice), " << o.silo_beans
            << " beans filled by rain, then settle, rest, slide the gate open, discharge ==" << std::endl;
  std::vector<Measurement> out;
  std::string first_flow;
  for (const int threads : o.threads) {
    omp_set_num_threads(threads);
    SiloSystem system = make_silo_system(rc, 0.0);
    Simulation& sim = *system.sim;
    const auto& geo = system.geo;

    dem::SiloDischargeSettings p;
    const double bounding = sim.shape(system.bean_shape).bounding_radius_m;
    p.fill.region.radius_m = std::max(0.0, geo.barrel_radius_m() - bounding - 0.001);
    p.fill.region.z_min_m = geo.top_z_m() + bounding;
    p.fill.region.z_max_m = geo.top_z_m() + bounding + 0.05;
    p.fill.rate_per_s = rc.insertion_rate_per_s;
    p.fill.target_count = o.silo_beans;
    p.fill.seed = rc.seed;
    p.fill.initial_velocity_m_s = Vec3(0.0, 0.0, -1.0);
    p.settle_kinetic_energy_J = rc.settle_kinetic_energy_J;
    p.max_settle_time_s = rc.max_settle_time_s;
    p.rest_time_s = rc.rest_time_s;
    p.gate = dem::GateOpening::slide;
    p.gate_speed_m_s = rc.gate_speed_m_s;
    p.gate_travel_m = 1.5 * geo.orifice_diameter_m + 0.01;
    p.removal_z_m = rc.removal_z_m;
    p.max_discharge_time_s = rc.max_discharge_time_s;
    p.jam_time_s = rc.jam_time_s;
    p.empty_fraction = 0.0;
    p.load_cell_interval_s = rc.load_cell_interval_s;
    // A "snapshot" every step, used only to count the bodies present (no output is written).
    p.snapshot_interval_s = rc.time_step_s;
    p.progress_interval_s = 60.0;

    // Particle-steps: each observed count stands for the steps since the previous observation.
    // During the fill the observer runs between the insertion and the step, elsewhere after the
    // step and before the removal of departed beans, so the sum is exact to within one step per
    // inserted bean.
    double particle_steps = 0.0;
    std::uint64_t last_steps = sim.steps_done();
    auto count = [&](const Simulation& s) {
      const std::uint64_t n = s.steps_done();
      particle_steps += static_cast<double>(s.num_bodies()) * static_cast<double>(n - last_steps);
      last_steps = n;
    };
    struct Phase {
      std::string name;
      double wall0 = 0.0, particle_steps0 = 0.0;
      std::uint64_t steps0 = 0;
    };
    std::vector<Phase> phases;
    std::vector<std::string> phase_lines;
    auto close_phase = [&](const Simulation& s) {
      if (phases.empty()) return;
      const Phase& ph = phases.back();
      const double w = now_s() - ph.wall0;
      const double ps = particle_steps - ph.particle_steps0;
      const std::uint64_t n = s.steps_done() - ph.steps0;
      phase_lines.push_back("    " + ph.name + ": " + std::to_string(n) + " steps, " + format_g(ps, 4) +
                            " particle-steps, " + format_g(w, 4) + " s, " +
                            format_g(w > 0 ? ps / w : 0.0, 4) + " particle-steps/s");
    };
    dem::SiloDischarge::Observers obs;
    obs.snapshot = [&](const Simulation& s, dem::DischargePhase) { count(s); };
    obs.phase_change = [&](const Simulation& s, dem::DischargePhase phase) {
      count(s);
      close_phase(s);
      phases.push_back({dem::to_string(phase), now_s(), particle_steps, s.steps_done()});
    };
    obs.progress = [](const std::string& line) { std::cerr << "dem_throughput: silo: " << line << "\n"; };

    dem::SiloDischarge procedure(sim, p, system.bean_shape, system.gate_wall);
    const std::uint64_t steps0 = sim.steps_done();
    const double t0 = now_s();
    const dem::SiloDischargeResult r = procedure.run(obs);
    const double wall = now_s() - t0;
    count(sim);
    const std::uint64_t steps = sim.steps_done() - steps0;

    const std::string outcome = r.jammed ? "jammed" : r.emptied ? "emptied" : "time_limit";
    Measurement m;
    m.workload = "silo_run";
    m.threads = threads;
    m.particles = r.bodies_inserted;
    m.steps = steps;
    m.particle_steps = particle_steps;
    m.wall_s = wall;
    const std::string flow = format_g(r.flow_rate_kg_s, 6);
    std::string same = "reference";
    if (first_flow.empty()) {
      first_flow = flow + "/" + format_g(r.discharge_time_s, 8);
    } else {
      same = (flow + "/" + format_g(r.discharge_time_s, 8)) == first_flow ? "yes" : "NO";
    }
    m.extra = "simulated_s=" + format_g(sim.time_s(), 6) + " charge_kg=" + format_g(r.charge_kg, 6) +
              " settled=" + (r.settled ? "yes" : "no") + " outcome=" + outcome +
              " discharged_kg=" + format_g(r.discharged_kg, 6) +
              " discharge_time_s=" + format_g(r.discharge_time_s, 6) + " flow_rate_kg_s=" + flow +
              " same_result_as_first=" + same;
    m.note = format_g(r.charge_kg, 3) + " kg, " + outcome + ", flow " + format_g(r.flow_rate_kg_s, 3) +
             " kg/s over " + format_g(r.discharge_time_s, 3) + " s, same result as first: " + same;
    std::cout << "  threads=" << threads << ": " << steps << " steps (" << format_g(sim.time_s(), 4)
              << " s simulated: fill to " << format_g(r.fill_end_s, 3) << " s, settled at "
              << format_g(r.settle_end_s, 3) << " s" << (r.settled ? "" : " (time limit)")
              << ", gate opened at " << format_g(r.open_time_s, 3) << " s), " << format_g(wall, 4)
              << " s wall-clock\n";
    for (const auto& line : phase_lines) std::cout << line << "\n";
    print_machine_line(m);
    out.push_back(m);
  }
  return out;
}

void print_table(const std::vector<Measurement>& all) {
  std::cout << "\n== DEM throughput (particle-steps per second = bodies x steps / wall-clock s; higher is "
               "faster) ==\n";
  char line[512];
  std::snprintf(line, sizeof line, "%-12s %7s %9s %8s %13s %9s %14s %8s  %s", "workload", "threads",
                "particles", "steps", "particle-steps", "wall_s", "p-steps/s", "speed-up", "notes");
  std::cout << line << "\n";
  for (const auto& m : all) {
    double base = 0.0;
    for (const auto& b : all) {
      if (b.workload == m.workload) {
        base = b.rate();
        break;
      }
    }
    std::snprintf(line, sizeof line, "%-12s %7d %9llu %8llu %13.4g %9.3f %14.4g %8.2f  %s",
                  m.workload.c_str(), m.threads, static_cast<unsigned long long>(m.particles),
                  static_cast<unsigned long long>(m.steps), m.particle_steps, m.wall_s, m.rate(),
                  base > 0.0 ? m.rate() / base : 0.0, m.note.c_str());
    std::cout << line << "\n";
  }
  std::cout << "speed-up: against the first thread count of the same workload. "
               "silo_run particles: beans filled (bodies present vary over the run).\n";
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse_options(argc, argv);
  ReferenceCase rc;
  rc.skin_fraction = o.skin_fraction;
  std::cout << "dem_throughput: silo DEM throughput benchmark\n";
  std::cout << "case: 12 % soybeans as single spheres d = " << rc.bean_diameter_m * 1e3 << " mm, density "
            << rc.bean_density_kg_m3 << " kg/m3, E reduced to " << format_g(rc.bean_youngs_reduced_Pa, 3)
            << " Pa, nu " << rc.bean_poisson
            << "; Hertz-Mindlin, rolling type A; dt = " << format_g(rc.time_step_s, 3)
            << " s; reference silo, 40 mm orifice, " << rc.circumferential_segments << "-segment wall mesh\n";
  std::cout << "build: "
            <<
#ifdef NDEBUG
      "optimised (NDEBUG)"
#else
      "WARNING: assertions on (not a Release build): figures are not representative"
#endif
            << ", compiler " << __VERSION__ << ", OpenMP " << _OPENMP << ", " << omp_get_num_procs()
            << " processors available\n";
  std::cout << "options: beans=" << o.beans << " silo_beans=" << o.silo_beans << " steps=" << o.steps
            << " skin=" << o.skin_fraction << "d threads=";
  for (std::size_t i = 0; i < o.threads.size(); ++i) std::cout << (i ? "," : "") << o.threads[i];
  std::cout << " workload="
            << (o.run_bed && o.run_silo ? "all"
                : o.run_bed             ? "bed"
                                        : "silo")
            << (o.quick ? " (quick)" : "") << std::endl;
  std::cout << "load average at start (1, 5, 15 min): " << load_average() << "\n";
  {
    const std::string l1 = load_1min();
    char* end = nullptr;
    const double load = std::strtod(l1.c_str(), &end);
    if (end != l1.c_str() && load > 0.5) {
      std::cout << "WARNING: the machine is busy (load " << l1 << " on " << omp_get_num_procs()
                << " processors): the figures are distorted, and multi-thread runs can collapse when\n"
                   "         the threads wait on descheduled partners (see bench/README.md)\n";
    }
  }
  for (const int t : o.threads) {
    if (t > omp_get_num_procs()) {
      std::cout << "note: " << t << " threads on " << omp_get_num_procs()
                << " processors: oversubscribed, the figure says little\n";
    }
  }

  try {
    std::vector<Measurement> all;
    if (o.run_bed) {
      auto r = run_bed(rc, o);
      all.insert(all.end(), r.begin(), r.end());
    }
    if (o.run_silo) {
      auto r = run_silo(rc, o);
      all.insert(all.end(), r.begin(), r.end());
    }
    print_table(all);
    std::cout << "load average at end (1, 5, 15 min): " << load_average() << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "dem_throughput: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
