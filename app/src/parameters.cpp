// The input deck of a silo case: declaration, parsing and checking of the `.prm` entries.
//
// Reading a deck goes in four steps, and nothing is returned (or written by the caller) unless all
// of them pass:
//   1. declare every entry, with its pattern and documentation, in a fresh ParameterHandler, and
//      record each entry's pattern, unit and a human description of the pattern in a Schema;
//   2. scan the deck text with deal.II 9.4's line grammar (comments from '#', a trailing
//      backslash joins lines, `subsection NAME`, `set NAME = VALUE`, `end`), which maps every
//      `set` line to "Subsection/Entry" and its 1-based line, and reports unknown subsections,
//      unknown entries and values failing their pattern in short human words;
//   3. let ParameterHandler::parse_input read the same text (its own errors, which step 2 should
//      have caught already, are translated with the line map of step 2);
//   4. read the values into the structs and check what a pattern cannot express.
#include "silo/app/parameters.hpp"

#include "silo/dem/surface_triangulation.hpp"
#include "silo/geometry/wall_mesh.hpp"

#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <limits>
#include <locale>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace silo::app {

namespace {

std::string compose_what(const std::string& file, unsigned int line, const std::string& entry,
                         const std::string& message) {
  std::string what = file;
  if (line > 0) what += ":" + std::to_string(line);
  what += ": ";
  if (!entry.empty()) what += "entry '" + entry + "': ";
  what += message;
  return what;
}

}  // namespace

InputError::InputError(std::string file, unsigned int line, std::string entry, const std::string& message)
    : std::runtime_error(compose_what(file, line, entry, message)),
      file_(std::move(file)),
      line_(line),
      entry_(std::move(entry)) {}

namespace {

using dealii::ParameterHandler;
namespace Patterns = dealii::Patterns;

// ---------------------------------------------------------------------------------------------
// Small text helpers
// ---------------------------------------------------------------------------------------------

std::string trim(const std::string& s) {
  std::size_t begin = 0;
  std::size_t end = s.size();
  while (begin < end && std::isspace(static_cast<unsigned char>(s[begin]))) ++begin;
  while (end > begin && std::isspace(static_cast<unsigned char>(s[end - 1]))) --end;
  return s.substr(begin, end - begin);
}

bool starts_with(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

/// The shortest decimal text that reads back as exactly `v` ("0.15", "4000", "2.9329e+09").
std::string format_double(double v) {
  int first_precision = 1;
  const double magnitude = v < 0 ? -v : v;
  if (magnitude >= 1.0 && magnitude < 1e7) {
    // Print integers and moderate numbers without an exponent: 4000, not 4e+03.
    first_precision = 1;
    for (double p = 10.0; p <= magnitude; p *= 10.0) ++first_precision;
  }
  std::string text;
  for (int precision = first_precision; precision <= 17; ++precision) {
    std::ostringstream out;
    out.imbue(std::locale::classic());
    out.precision(precision);
    out << v;
    text = out.str();
    std::istringstream in(text);
    in.imbue(std::locale::classic());
    double back = 0.0;
    in >> back;
    if (back == v) break;
  }
  return text;
}

std::string join(const std::vector<std::string>& items, const std::string& separator) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += separator;
    out += items[i];
  }
  return out;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

/// The known name closest to `name`, or "" when none is close (typos, case slips).
std::string closest(const std::string& name, const std::vector<std::string>& known) {
  std::string best;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (const auto& candidate : known) {
    const std::size_t d = edit_distance(name, candidate);
    if (d < best_distance) {
      best_distance = d;
      best = candidate;
    }
  }
  const std::size_t allowed = std::max<std::size_t>(2, name.size() / 4);
  return best_distance <= allowed ? best : std::string();
}

// ---------------------------------------------------------------------------------------------
// Schema: what was declared, in words a user understands
// ---------------------------------------------------------------------------------------------

struct EntrySpec {
  std::string subsection;
  std::string name;
  std::unique_ptr<Patterns::PatternBase> pattern;
  std::string expected;  ///< "a Double in [0, 1]", "one of sphere|clump"
  std::string unit;      ///< "m", "Pa", "-" (dimensionless), or "" (text)
};

/// Declares entries into a ParameterHandler and remembers, per "Subsection/Entry", the pattern,
/// its human description and the unit, for error messages and for the deck scan.
class Schema {
public:
  explicit Schema(ParameterHandler& prm) : prm_(prm) {}

  void enter(const std::string& subsection) {
    prm_.enter_subsection(subsection);
    current_ = subsection;
    if (std::find(subsections_.begin(), subsections_.end(), subsection) == subsections_.end())
      subsections_.push_back(subsection);
  }
  void leave() {
    prm_.leave_subsection();
    current_.clear();
  }

  /// A real number in [lo, hi], in `unit`.
  void real(const std::string& name, double default_value, double lo, double hi, const std::string& unit,
            const std::string& documentation) {
    add(name, format_double(default_value), Patterns::Double(lo, hi),
        "a Double in [" + format_double(lo) + ", " + format_double(hi) + "]", unit, documentation);
  }
  /// An integer in [lo, hi].
  void integer(const std::string& name, unsigned int default_value, int lo, int hi, const std::string& unit,
               const std::string& documentation) {
    add(name, std::to_string(default_value), Patterns::Integer(lo, hi),
        "an Integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]", unit, documentation);
  }
  /// One of the '|'-separated `options`.
  void selection(const std::string& name, const std::string& default_value, const std::string& options,
                 const std::string& documentation) {
    add(name, default_value, Patterns::Selection(options), "one of " + options, "", documentation);
  }
  /// A file path, or a keyword in its place; checked after parsing.
  void path(const std::string& name, const std::string& default_value, const std::string& documentation) {
    add(name, default_value, Patterns::Anything(), "a file path", "", documentation);
  }

  const EntrySpec* find(const std::string& key) const {
    const auto it = entries_.find(key);
    return it == entries_.end() ? nullptr : &it->second;
  }
  bool has_subsection(const std::string& subsection) const {
    return std::find(subsections_.begin(), subsections_.end(), subsection) != subsections_.end();
  }
  const std::vector<std::string>& subsections() const { return subsections_; }
  std::vector<std::string> entries_of(const std::string& subsection) const {
    std::vector<std::string> names;
    for (const auto& key : order_) {
      const EntrySpec& spec = entries_.at(key);
      if (spec.subsection == subsection) names.push_back(spec.name);
    }
    return names;
  }
  const std::string& unit_of(const std::string& key) const { return entries_.at(key).unit; }

private:
  void add(const std::string& name, const std::string& default_value, const Patterns::PatternBase& pattern,
           std::string expected, const std::string& unit, const std::string& documentation) {
    // deal.II's PRM output does not show the pattern: state it in the documentation.
    const bool free_text = dynamic_cast<const Patterns::Anything*>(&pattern) != nullptr;
    prm_.declare_entry(name, default_value, pattern,
                       free_text ? documentation : documentation + " Pattern: " + expected + ".");
    const std::string key = current_ + "/" + name;
    EntrySpec spec{current_, name, pattern.clone(), std::move(expected), unit};
    entries_.emplace(key, std::move(spec));
    order_.push_back(key);
  }

  ParameterHandler& prm_;
  std::string current_;
  std::vector<std::string> subsections_;
  std::map<std::string, EntrySpec> entries_;
  std::vector<std::string> order_;
};

// ---------------------------------------------------------------------------------------------
// One declare/parse pair per subsection (declare_parameters / parse_parameters as in the deal.II
// tutorials; the parse side reads through subsection paths, so it works on a const handler).
// ---------------------------------------------------------------------------------------------

constexpr double kMaxLength_m = 10.0;        // a lab or pilot silo; DEM of larger is out of reach
constexpr double kMaxModulus_Pa = 1e12;      // above diamond
constexpr double kMaxDensity_kg_m3 = 20000;  // tungsten: 19300
constexpr double kMaxTime_s = 86400.0;       // one day of simulated (or wall-clock) time
constexpr int kMaxCount = 100000000;

void declare_parameters(Schema& s, const RunParameters& d) {
  s.enter("Run");
  s.integer("Seed", d.seed, 0, std::numeric_limits<int>::max(), "-",
            "Seed of the random numbers (insertion positions and velocities); the same seed "
            "repeats a run (dimensionless integer).");
  s.integer("Threads", d.threads, 0, 1024, "-",
            "Number of OpenMP threads of the DEM core; 0 leaves it to OpenMP (OMP_NUM_THREADS or "
            "all cores).");
  s.real("Progress interval", d.progress_interval_s, 0.0, kMaxTime_s, "s",
         "Wall-clock time between two progress lines on the terminal, in s (> 0).");
  s.leave();
}

void parse_parameters(const ParameterHandler& prm, RunParameters& p) {
  const std::vector<std::string> path{"Run"};
  p.seed = static_cast<unsigned int>(prm.get_integer(path, "Seed"));
  p.threads = static_cast<unsigned int>(prm.get_integer(path, "Threads"));
  p.progress_interval_s = prm.get_double(path, "Progress interval");
}

void declare_parameters(Schema& s, const GeometryParameters& d) {
  s.enter("Geometry");
  s.real("Barrel inner diameter", d.barrel_inner_diameter_m, 0.0, kMaxLength_m, "m",
         "Inner diameter of the cylindrical barrel, in m. Not stated by the study: 150 mm holds "
         "its charge of about 7 kg (assumed).");
  s.real("Barrel height", d.barrel_height_m, 0.0, kMaxLength_m, "m",
         "Height of the vertical barrel wall above the barrel-hopper transition, in m (study: "
         "500 mm).");
  s.real("Hopper angle", d.hopper_angle_deg, 0.0, 90.0, "deg",
         "Inclination of the conical hopper wall, in deg, strictly between 0 and 90, measured as "
         "'Hopper angle convention' says (study: 55 deg, read as to the horizontal).");
  s.selection("Hopper angle convention", d.hopper_angle_convention, "to horizontal|half-angle from vertical",
              "How 'Hopper angle' is measured: the wall against the horizontal, or the cone "
              "half-angle from the vertical axis (= 90 deg minus the former).");
  s.real("Orifice diameter", d.orifice_diameter_m, 0.0, kMaxLength_m, "m",
         "Diameter of the circular outlet at the bottom of the hopper, in m (study: 40, 50 or "
         "60 mm).");
  s.real("Barrel wall thickness", d.barrel_wall_thickness_m, 0.0, 1.0, "m",
         "Thickness of the acrylic barrel wall, in m. Not stated by the study: 3 mm is a common "
         "wall of a 150 mm acrylic tube (assumed).");
  s.real("Hopper wall thickness", d.hopper_wall_thickness_m, 0.0, 1.0, "m",
         "Thickness of the acrylic hopper wall, in m. Not stated by the study: 3 mm, as the "
         "barrel (assumed).");
  s.path("Wall mesh", d.wall_mesh,
         "'generated' builds the wall mesh from the dimensions above; otherwise the path of the "
         "inner wall surface as a triangulated STL (.stl) or Gmsh ASCII (.msh, format 2.2 or 4.1) "
         "file (a relative path starts at the deck's folder). Regions named 'barrel' and 'hopper' "
         "(Gmsh physical surfaces, or named solids of an ASCII STL) give each triangle its wall "
         "region; an untagged surface is tagged from the dimensions above. The normals must point "
         "into the silo. meshes/reference holds the generated walls of the study's three silos.");
  s.real("Wall mesh length unit", d.wall_mesh_length_unit_m, 0.0, 1.0, "m",
         "Length of one unit of the wall mesh file, in m: 1 for a file in metres, 0.001 for one "
         "in millimetres (not used by a generated mesh).");
  s.integer("Circumferential segments", d.circumferential_segments, 8, 4096, "-",
            "Number of facets around the circumference of the generated wall mesh "
            "(dimensionless).");
  s.leave();
}

void parse_parameters(const ParameterHandler& prm, GeometryParameters& p) {
  const std::vector<std::string> path{"Geometry"};
  p.barrel_inner_diameter_m = prm.get_double(path, "Barrel inner diameter");
  p.barrel_height_m = prm.get_double(path, "Barrel height");
  p.hopper_angle_deg = prm.get_double(path, "Hopper angle");
  p.hopper_angle_convention = prm.get(path, "Hopper angle convention");
  p.orifice_diameter_m = prm.get_double(path, "Orifice diameter");
  p.barrel_wall_thickness_m = prm.get_double(path, "Barrel wall thickness");
  p.hopper_wall_thickness_m = prm.get_double(path, "Hopper wall thickness");
  p.wall_mesh = prm.get(path, "Wall mesh");
  p.wall_mesh_length_unit_m = prm.get_double(path, "Wall mesh length unit");
  p.circumferential_segments = static_cast<unsigned int>(prm.get_integer(path, "Circumferential segments"));
}

void declare_parameters(Schema& s, const BeanParameters& d) {
  s.enter("Bean");
  s.real("Moisture content", d.moisture_content_pct, 0.0, 100.0, "%",
         "Moisture content of the beans, wet basis, in % (recorded only; it sets no other "
         "value).");
  s.selection("Shape", d.shape, "sphere|clump",
              "'sphere': one sphere of 'Diameter' (the study's 12 % beans); 'clump': three "
              "overlapping spheres sized to 'Length', 'Width', 'Thickness' (its 60 % beans).");
  s.real("Diameter", d.diameter_m, 0.0, 1.0, "m",
         "Sphere diameter, in m: the geometric mean d_mean = (L W T)^(1/3) (study, 12 %: "
         "7.88 mm).");
  s.real("Length", d.length_m, 0.0, 1.0, "m",
         "Bean length, the largest dimension, for the clump shape, in m (study, 12 %: 8.20 mm).");
  s.real("Width", d.width_m, 0.0, 1.0, "m",
         "Bean width for the clump shape, in m, not above 'Length' (study, 12 %: 7.52 mm).");
  s.real("Thickness", d.thickness_m, 0.0, 1.0, "m",
         "Bean thickness for the clump shape, in m, not above 'Length' (study, 12 %: 7.93 mm).");
  s.real("Density", d.density_kg_m3, 0.0, kMaxDensity_kg_m3, "kg/m3",
         "Particle (true) density of one bean, in kg/m3. Not measured by the study: 1200 is an "
         "assumed value typical of dry soybean kernels; derive or calibrate it for wet beans.");
  s.real("Young's modulus", d.youngs_modulus_Pa, 0.0, kMaxModulus_Pa, "Pa",
         "Young's modulus of a bean from plate compression, in Pa (study, 12 %: 2932.9 MPa); "
         "contacts use 'Integration/Reduced Young's modulus' unless that is 0.");
  s.real("Poisson's ratio", d.poisson_ratio, -1.0, 0.5, "-",
         "Poisson's ratio of a bean, dimensionless, strictly between -1 and 0.5 (study, 12 %: "
         "0.138).");
  s.real("Size spread", d.size_spread, 0.0, 0.3, "-",
         "Relative standard deviation of the bean size, dimensionless: the beans are drawn from five "
         "equally likely size classes, every dimension scaled by 1 + s z_k / z_rms (z_k the normal "
         "quantiles), of mean 1 and sd exactly s. 0: one size.");
  s.leave();
}

void parse_parameters(const ParameterHandler& prm, BeanParameters& p) {
  const std::vector<std::string> path{"Bean"};
  p.moisture_content_pct = prm.get_double(path, "Moisture content");
  p.shape = prm.get(path, "Shape");
  p.diameter_m = prm.get_double(path, "Diameter");
  p.length_m = prm.get_double(path, "Length");
  p.width_m = prm.get_double(path, "Width");
  p.thickness_m = prm.get_double(path, "Thickness");
  p.density_kg_m3 = prm.get_double(path, "Density");
  p.youngs_modulus_Pa = prm.get_double(path, "Young's modulus");
  p.poisson_ratio = prm.get_double(path, "Poisson's ratio");
  p.size_spread = prm.get_double(path, "Size spread");
}

void declare_parameters(Schema& s, const WallMaterialParameters& d) {
  s.enter("Wall material");
  s.real("Density", d.density_kg_m3, 0.0, kMaxDensity_kg_m3, "kg/m3",
         "Density of the wall material, in kg/m3 (PMMA: 1190).");
  s.real("Young's modulus", d.youngs_modulus_Pa, 0.0, kMaxModulus_Pa, "Pa",
         "Young's modulus of the wall material, in Pa (PMMA: 3.3 GPa extruded, 3.28 GPa cast).");
  s.real("Poisson's ratio", d.poisson_ratio, -1.0, 0.5, "-",
         "Poisson's ratio of the wall material, dimensionless, strictly between -1 and 0.5 "
         "(PMMA: 0.35-0.37).");
  s.real("Contact compliance", d.contact_compliance_m_per_N, 0.0, 1.0, "m/N",
         "Local normal compliance of the wall behind a bean's contact, in m/N: the wall's deflection "
         "under a point load per newton, a spring in series with the Hertz contact "
         "(dem/include/silo/dem/contact/wall_compliance.hpp). 0 (the default): a rigid wall support. "
         "A 3 mm acrylic barrel of 150 mm gives R sqrt(3 (1 - nu^2)) / (4 E t^2) = 1.0e-6 m/N.");
  s.leave();
}

void parse_parameters(const ParameterHandler& prm, WallMaterialParameters& p) {
  const std::vector<std::string> path{"Wall material"};
  p.density_kg_m3 = prm.get_double(path, "Density");
  p.youngs_modulus_Pa = prm.get_double(path, "Young's modulus");
  p.poisson_ratio = prm.get_double(path, "Poisson's ratio");
  p.contact_compliance_m_per_N = prm.get_double(path, "Contact compliance");
}

/// Particle-particle and Particle-wall share one struct; only the documentation differs.
void declare_parameters(Schema& s, const std::string& subsection, const InteractionParameters& d) {
  const bool pp = subsection == "Particle-particle";
  s.enter(subsection);
  s.real("Restitution", d.restitution, 0.0, 1.0, "-",
         pp ? "Coefficient of restitution of bean-bean impacts, dimensionless, in (0, 1]. The "
              "study measured 0.434 (12 %) by pendulum but its model used the particle-wall "
              "value; the default 0.5 is a generic placeholder."
            : "Coefficient of restitution of a bean dropped on acrylic, dimensionless, in (0, 1] "
              "(study, 12 %: 0.367); the default 0.5 is a generic placeholder.");
  s.real("Friction", d.friction, 0.0, 10.0, "-",
         pp ? "Coulomb sliding friction coefficient bean-bean, dimensionless. Not measured by "
              "the study: the default 0.3 is a common guess for soybeans (calibrate it)."
            : "Static friction coefficient bean-acrylic from a tilting plane, dimensionless "
              "(study, 12 %: 0.267); the default 0.3 is a generic placeholder.");
  s.real("Rolling friction", d.rolling_friction, 0.0, 1.0, "-",
         pp ? "Rolling friction coefficient mu_r bean-bean, dimensionless. Not measured by the "
              "study: the default 0.05 is a guess (calibrate it)."
            : "Rolling friction coefficient mu_r = h / d bean-acrylic from a roll-out test, "
              "dimensionless (study, 12 %: 0.043); the default 0.05 is a generic placeholder.");
  if (pp) {
    s.real("Liquid bridge volume", d.liquid_bridge_volume_m3, 0.0, 1e-6, "m3",
           "Liquid volume of one capillary bridge between two wet beans, in m3 (>= 0; 0: dry beans, no "
           "cohesion). A bridge forms when two beans touch and pulls them together with Rabinovich's "
           "force, 2 pi R gamma cos(theta) at contact, until the gap reaches (1 + theta/2) V^(1/3) "
           "(dem/include/silo/dem/contact/capillary_bridge.hpp). Not measured by the study.");
    s.real("Surface tension", d.surface_tension_N_m, 0.0, 1.0, "N/m",
           "Surface tension of the bridge liquid, in N/m (water at 25 C: 0.072).");
    s.real("Contact angle", d.contact_angle_deg, 0.0, 89.9, "deg",
           "Contact angle of the bridge liquid on the bean surface, in degrees, in [0, 90).");
  }
  s.leave();
}

void parse_parameters(const ParameterHandler& prm, const std::string& subsection, InteractionParameters& p) {
  const std::vector<std::string> path{subsection};
  p.restitution = prm.get_double(path, "Restitution");
  p.friction = prm.get_double(path, "Friction");
  p.rolling_friction = prm.get_double(path, "Rolling friction");
  if (subsection == "Particle-particle") {
    p.liquid_bridge_volume_m3 = prm.get_double(path, "Liquid bridge volume");
    p.surface_tension_N_m = prm.get_double(path, "Surface tension");
    p.contact_angle_deg = prm.get_double(path, "Contact angle");
  }
}

void declare_parameters(Schema& s, const ContactModelParameters& d) {
  s.enter("Contact model");
  s.selection("Normal-tangential law", d.normal_tangential_law, "hertz-mindlin",
              "Hertz-Mindlin no-slip springs with viscous damping from the restitution and a "
              "Coulomb slider, as in the study.");
  s.selection("Rolling resistance", d.rolling_resistance, "none|type A|type C",
              "Rolling resistance: 'type A' = constant torque mu_r R* F_n (EDEM's default), "
              "'type C' = elastic-plastic spring-dashpot; a mu_r fitted to one does not fit the "
              "other.");
  s.real("Rolling damping ratio", d.rolling_damping_ratio, 0.0, 1.0, "-",
         "Damping ratio of the type C rolling dashpot, dimensionless, in [0, 1] (0.3 as in Ai et "
         "al. 2011); not used by the other models.");
  s.leave();
}

void parse_parameters(const ParameterHandler& prm, ContactModelParameters& p) {
  const std::vector<std::string> path{"Contact model"};
  p.normal_tangential_law = prm.get(path, "Normal-tangential law");
  p.rolling_resistance = prm.get(path, "Rolling resistance");
  p.rolling_damping_ratio = prm.get_double(path, "Rolling damping ratio");
}

void declare_parameters(Schema& s, const IntegrationParameters& d) {
  s.enter("Integration");
  s.real("Time step", d.time_step_s, 0.0, 0.01, "s",
         "DEM time step, in s (> 0); keep it at 10-20 % of the Rayleigh time (12 % beans: "
         "1.33e-5 s at the measured modulus, 1.02e-4 s at 5e7 Pa).");
  s.real("Reduced Young's modulus", d.reduced_youngs_modulus_Pa, 0.0, kMaxModulus_Pa, "Pa",
         "Bean Young's modulus used by the contact law, in Pa, not above 'Bean/Young's "
         "modulus'; 0 uses that one. 5e7 Pa kept the 12 % / 40 mm flow rate within 1 % "
         "(LIGGGHTS).");
  s.real("Gravity", d.gravity_m_s2, 0.0, 100.0, "m/s2",
         "Gravitational acceleration along the silo axis, downwards, in m/s2 (> 0).");
  s.real("Verlet skin", d.skin_fraction, 0.0, 2.0, "-",
         "Verlet skin of the neighbour lists, as a fraction of the largest sphere diameter, "
         "dimensionless (> 0).");
  s.leave();
}

void parse_parameters(const ParameterHandler& prm, IntegrationParameters& p) {
  const std::vector<std::string> path{"Integration"};
  p.time_step_s = prm.get_double(path, "Time step");
  p.reduced_youngs_modulus_Pa = prm.get_double(path, "Reduced Young's modulus");
  p.gravity_m_s2 = prm.get_double(path, "Gravity");
  p.skin_fraction = prm.get_double(path, "Verlet skin");
}

void declare_parameters(Schema& s, const ProcedureParameters& d) {
  s.enter("Procedure");
  s.real("Fill mass", d.fill_mass_kg, 0.0, 1000.0, "kg",
         "Mass of beans to charge, in kg, used when 'Fill count' is 0 (study: about 7 kg).");
  s.integer("Fill count", d.fill_count, 0, kMaxCount, "beans",
            "Number of beans to charge; 0 charges 'Fill mass' instead.");
  s.real("Insertion rate", d.insertion_rate_per_s, 0.0, 1e7, "beans/s",
         "Rate at which beans are inserted above the bed while filling, in beans/s (> 0).");
  s.real("Settled kinetic energy", d.settle_kinetic_energy_J, 0.0, 1.0, "J",
         "The charge counts as settled once the mean kinetic energy per bean is below this, in "
         "J (> 0).");
  s.real("Maximum settle time", d.max_settle_time_s, 0.0, kMaxTime_s, "s",
         "Longest wait for the charge to settle after the last insertion, in s (> 0).");
  s.real("Rest time", d.rest_time_s, 0.0, kMaxTime_s, "s",
         "Rest after settling, before the gate opens, in s (the study rested 30 min; a settled "
         "DEM bed needs far less).");
  s.selection("Gate", d.gate, "slide|vanish",
              "How the orifice opens: 'slide' moves a plate away at 'Gate speed', 'vanish' "
              "removes it at once.");
  s.real("Gate speed", d.gate_speed_m_s, 0.0, 100.0, "m/s",
         "Speed of the sliding gate plate, in m/s (> 0; slide only).");
  s.real("Maximum discharge time", d.max_discharge_time_s, 0.0, kMaxTime_s, "s",
         "Longest simulated discharge after the gate opens, in s (> 0).");
  s.real("Jam time", d.jam_time_s, 0.0, kMaxTime_s, "s",
         "The discharge counts as jammed when no bean has left for this long, in s (> 0).");
  s.real("Jam residue fraction", d.jam_residue_fraction, 0.0, 1.0, "-",
         "A discharge whose flow stops with at most this fraction of the charged mass left has "
         "emptied but for a residue (beans lodged on the hopper wall), not jammed; dimensionless, "
         "in [0, 1).");
  s.real("Empty fraction", d.empty_fraction, 0.0, 1.0, "-",
         "The discharge ends once at most this fraction of the charged beans is left in the "
         "silo, dimensionless, in [0, 1).");
  s.leave();
}

void parse_parameters(const ParameterHandler& prm, ProcedureParameters& p) {
  const std::vector<std::string> path{"Procedure"};
  p.fill_mass_kg = prm.get_double(path, "Fill mass");
  p.fill_count = static_cast<unsigned int>(prm.get_integer(path, "Fill count"));
  p.insertion_rate_per_s = prm.get_double(path, "Insertion rate");
  p.settle_kinetic_energy_J = prm.get_double(path, "Settled kinetic energy");
  p.max_settle_time_s = prm.get_double(path, "Maximum settle time");
  p.rest_time_s = prm.get_double(path, "Rest time");
  p.gate = prm.get(path, "Gate");
  p.gate_speed_m_s = prm.get_double(path, "Gate speed");
  p.max_discharge_time_s = prm.get_double(path, "Maximum discharge time");
  p.jam_time_s = prm.get_double(path, "Jam time");
  p.jam_residue_fraction = prm.get_double(path, "Jam residue fraction");
  p.empty_fraction = prm.get_double(path, "Empty fraction");
}

void declare_parameters(Schema& s, const OutputParameters& d) {
  s.enter("Output");
  s.real("Snapshot interval", d.snapshot_interval_s, 0.0, kMaxTime_s, "s",
         "Simulated time between two particle snapshots, in s; 0 writes none.");
  s.real("Load cell interval", d.load_cell_interval_s, 0.0, kMaxTime_s, "s",
         "Simulated time between two samples of the discharged mass (the load cell), in s "
         "(> 0).");
  s.real("Sensor interval", d.sensor_interval_s, 0.0, kMaxTime_s, "s",
         "Averaging interval of the wall pressure sensors A-E, in s (> 0): each sample is the mean "
         "traction over the interval before it.");
  s.real("Wall load window", d.wall_load_window_s, 0.0, kMaxTime_s, "s",
         "Length of the consecutive windows over which every wall element's impulse is written "
         "(dem/wall_loads.csv), in s (> 0).");
  s.real("Profile band height", d.profile_band_height_m, 0.0, 1.0, "m",
         "Height of the bands of the settled wall pressure profile (dem/rest_wall_profile.csv: the "
         "wall loads averaged over the rest before the gate opens), in m (> 0); hopper and barrel "
         "are split into equal bands no higher than this, meeting at the transition.");
  s.real("Checkpoint interval", d.checkpoint_interval_s, 0.0, 1e7, "s",
         "Wall-clock time between checkpoints of a DEM run (dem/checkpoint.bin), in s; 0 writes none. "
         "A stopped run (Ctrl-C, a time limit, a lost machine) continues from the latest with "
         "`silo dem CASE --out DIR --resume`, to the bitwise same results; the checkpoint is removed "
         "when the run ends. Neither this entry nor Run/Threads nor Run/Progress interval changes "
         "the results, so they may differ when resuming.");
  s.leave();
}

void parse_parameters(const ParameterHandler& prm, OutputParameters& p) {
  const std::vector<std::string> path{"Output"};
  p.snapshot_interval_s = prm.get_double(path, "Snapshot interval");
  p.load_cell_interval_s = prm.get_double(path, "Load cell interval");
  p.sensor_interval_s = prm.get_double(path, "Sensor interval");
  p.wall_load_window_s = prm.get_double(path, "Wall load window");
  p.profile_band_height_m = prm.get_double(path, "Profile band height");
  p.checkpoint_interval_s = prm.get_double(path, "Checkpoint interval");
}

void declare_parameters(Schema& s, const ShellModelParameters& d) {
  s.enter("Shell model");
  s.integer("Degree", d.degree, 1, 6, "-",
            "Polynomial degree p of the shell's FE_Q displacement and rotation fields and of the "
            "MappingQ geometry (p = 4 passes the locking benchmarks on coarse meshes; fem/DESIGN.md).");
  s.integer("Circumferential cells", d.circumferential_cells, 4, 4096, "cells",
            "Cells around the circumference; a multiple of 4 (the supports sit at 0, 90 and 180 deg).");
  s.integer("Barrel meridional cells", d.barrel_meridional_cells, 0, 100000, "cells",
            "Cells along the barrel's meridian; 0 gives near-square cells.");
  s.integer("Hopper meridional cells", d.hopper_meridional_cells, 0, 100000, "cells",
            "Cells along the hopper's meridian; 0 gives near-square cells.");
  s.integer("Global refinements", d.global_refinements, 0, 6, "-",
            "Global refinements of the shell mesh after it is built.");
  s.selection("Support", d.support, "ring at junction|top rim suspension|clamped base flange",
              "How the silo is held: a ring support (u_z = 0) at the barrel-hopper junction, a "
              "suspension from the top rim (u_z = 0 there), or a flange clamping the orifice rim.");
  s.selection("Self weight", d.self_weight ? "true" : "false", "true|false",
              "Add the wall's own weight (Wall material/Density, Integration/Gravity) to every load case.");
  s.selection("Buckling analysis", d.buckling_analysis ? "true" : "false", "true|false",
              "Also compute the linear buckling (LBA) load factor of the load case with SLEPc.");
  s.leave();
}

void parse_parameters(const ParameterHandler& prm, ShellModelParameters& p) {
  const std::vector<std::string> path{"Shell model"};
  p.degree = static_cast<unsigned int>(prm.get_integer(path, "Degree"));
  p.circumferential_cells = static_cast<unsigned int>(prm.get_integer(path, "Circumferential cells"));
  p.barrel_meridional_cells = static_cast<unsigned int>(prm.get_integer(path, "Barrel meridional cells"));
  p.hopper_meridional_cells = static_cast<unsigned int>(prm.get_integer(path, "Hopper meridional cells"));
  p.global_refinements = static_cast<unsigned int>(prm.get_integer(path, "Global refinements"));
  p.support = prm.get(path, "Support");
  p.self_weight = prm.get(path, "Self weight") == "true";
  p.buckling_analysis = prm.get(path, "Buckling analysis") == "true";
}

void declare_parameters(Schema& s, const SiloLoadParameters& d) {
  s.enter("Silo loads");
  s.real("Bulk unit weight", d.bulk_unit_weight_N_m3, 0.0, 1e6, "N/m^3",
         "Unit weight gamma of the stored solid for the EN 1991-4 style load cases, in N/m^3 "
         "(soybeans at 12 %: bulk density about 750 kg/m^3).");
  s.real("Lateral pressure ratio", d.lateral_pressure_ratio, 0.0, 1.5, "-",
         "Janssen's K (EN 1991-4 takes 1.1 (1 - sin phi_i); about 0.63 for soya beans), in (0, 1.5].");
  s.real("Wall friction barrel", d.wall_friction_barrel, 0.0, 5.0, "-",
         "Wall friction coefficient mu of the solid on the barrel (12 % beans on acrylic: 0.267).");
  s.real("Wall friction hopper", d.wall_friction_hopper, 0.0, 5.0, "-",
         "Wall friction coefficient mu_h of the solid on the hopper.");
  s.real("Internal friction angle", d.internal_friction_angle_deg, 0.0, 89.0, "deg",
         "Effective angle of internal friction phi_i, in deg, for the hopper discharge pressure "
         "ratio F_e; must exceed the hopper wall friction angle.");
  s.real("Discharge factor C_h", d.discharge_factor_C_h, 1.0, 10.0, "-",
         "Discharge magnifier on the barrel's normal pressure.");
  s.real("Discharge factor C_w", d.discharge_factor_C_w, 1.0, 10.0, "-",
         "Discharge magnifier on the barrel's wall friction.");
  s.real("Bottom load factor C_b", d.bottom_load_factor_C_b, 1.0, 10.0, "-",
         "Magnifier on the vertical stress at the transition that loads the hopper.");
  s.leave();
}

void parse_parameters(const ParameterHandler& prm, SiloLoadParameters& p) {
  const std::vector<std::string> path{"Silo loads"};
  p.bulk_unit_weight_N_m3 = prm.get_double(path, "Bulk unit weight");
  p.lateral_pressure_ratio = prm.get_double(path, "Lateral pressure ratio");
  p.wall_friction_barrel = prm.get_double(path, "Wall friction barrel");
  p.wall_friction_hopper = prm.get_double(path, "Wall friction hopper");
  p.internal_friction_angle_deg = prm.get_double(path, "Internal friction angle");
  p.discharge_factor_C_h = prm.get_double(path, "Discharge factor C_h");
  p.discharge_factor_C_w = prm.get_double(path, "Discharge factor C_w");
  p.bottom_load_factor_C_b = prm.get_double(path, "Bottom load factor C_b");
}

void declare_parameters(Schema& s, const WallCheckParameters& d) {
  s.enter("Wall check");
  s.real("Allowable stress", d.allowable_stress_Pa, 0.0, 1e10, "Pa",
         "Design stress the wall's von Mises and largest tensile principal stress are checked against, in "
         "Pa (default: the long-term design stress of PMMA, 5 MPa).");
  s.real("Deflection limit", d.deflection_limit_m, 0.0, 1.0, "m", "Largest wall deflection allowed, in m.");
  s.real("Required LBA factor", d.required_lba_factor, 0.0, 1e6, "-",
         "Smallest acceptable linear buckling load factor (the knock-down of a real, imperfect shell of "
         "R/t = 25 in axial compression is about 0.76 by NASA SP-8007, so 2 leaves a margin of 1.5).");
  s.selection("Buckling analysis", d.buckling_analysis ? "true" : "false", "true|false",
              "Compute the linear buckling (LBA) load factor of every load case (SLEPc).");
  s.real("Envelope window", d.envelope_window_s, 0.0, 1e3, "s",
         "Length of the averaging window of the discharge-peak envelope, in s (a whole number of "
         "Output/Wall load windows is best; the spans are built from them).");
  s.real(
      "Envelope patch size", d.envelope_patch_m, 0.0, 10.0, "m",
      "Side of the wall patches, in m, over which the discharge-peak envelope picks its worst span (default: "
      "the 38 mm side of the study's pressure sensors).");
  s.real("Geometry tolerance", d.geometry_tolerance_m, 0.0, 1.0, "m",
         "Largest distance, in m, of a DEM wall triangle's centroid from the shell's inner face before the "
         "two are refused as different silos.");
  s.selection("Mesh sensitivity", d.mesh_sensitivity ? "true" : "false", "true|false",
              "Solve the governing load case again on a coarser shell mesh (one global refinement "
              "less, or about half the cells along the meridian and around) and report the change of its "
              "peak stress.");
  s.leave();
}

void parse_parameters(const ParameterHandler& prm, WallCheckParameters& p) {
  const std::vector<std::string> path{"Wall check"};
  p.allowable_stress_Pa = prm.get_double(path, "Allowable stress");
  p.deflection_limit_m = prm.get_double(path, "Deflection limit");
  p.required_lba_factor = prm.get_double(path, "Required LBA factor");
  p.buckling_analysis = prm.get(path, "Buckling analysis") == "true";
  p.envelope_window_s = prm.get_double(path, "Envelope window");
  p.envelope_patch_m = prm.get_double(path, "Envelope patch size");
  p.geometry_tolerance_m = prm.get_double(path, "Geometry tolerance");
  p.mesh_sensitivity = prm.get(path, "Mesh sensitivity") == "true";
}

void declare_all(Schema& s) {
  const CaseParameters d;
  declare_parameters(s, d.run);
  declare_parameters(s, d.geometry);
  declare_parameters(s, d.bean);
  declare_parameters(s, d.wall_material);
  declare_parameters(s, "Particle-particle", d.particle_particle);
  declare_parameters(s, "Particle-wall", d.particle_wall);
  declare_parameters(s, d.contact_model);
  declare_parameters(s, d.integration);
  declare_parameters(s, d.procedure);
  declare_parameters(s, d.output);
  declare_parameters(s, d.shell_model);
  declare_parameters(s, d.silo_loads);
  declare_parameters(s, d.wall_check);
}

void parse_all(const ParameterHandler& prm, CaseParameters& c) {
  parse_parameters(prm, c.run);
  parse_parameters(prm, c.geometry);
  parse_parameters(prm, c.bean);
  parse_parameters(prm, c.wall_material);
  parse_parameters(prm, "Particle-particle", c.particle_particle);
  parse_parameters(prm, "Particle-wall", c.particle_wall);
  parse_parameters(prm, c.contact_model);
  parse_parameters(prm, c.integration);
  parse_parameters(prm, c.procedure);
  parse_parameters(prm, c.output);
  parse_parameters(prm, c.shell_model);
  parse_parameters(prm, c.silo_loads);
  parse_parameters(prm, c.wall_check);
}

// ---------------------------------------------------------------------------------------------
// Deck scan: deal.II 9.4's line grammar, with a line map and human errors
// ---------------------------------------------------------------------------------------------

struct Statement {
  unsigned int first_line;  ///< where the statement starts (reported in errors)
  unsigned int last_line;   ///< where it ends (deal.II reports this one for joined lines)
  std::string key;          ///< "Subsection/Entry" for `set`, the subsection for `subsection`
};

struct DeckScan {
  std::map<std::string, unsigned int> set_lines;  ///< "Subsection/Entry" -> 1-based line
  std::vector<Statement> statements;

  unsigned int line_of(const std::string& key) const {
    const auto it = set_lines.find(key);
    return it == set_lines.end() ? 0 : it->second;
  }
  bool is_set(const std::string& key) const { return set_lines.count(key) > 0; }
};

class Scanner {
public:
  Scanner(const Schema& schema, const std::string& name) : schema_(schema), name_(name) {}

  DeckScan scan(const std::string& text) {
    std::istringstream in(text);
    std::string raw;
    std::string joined;
    unsigned int line = 0;
    unsigned int first = 0;
    bool continued = false;
    while (std::getline(in, raw)) {
      ++line;
      std::string piece = trim(raw);
      if (!continued) first = line;
      if (!piece.empty() && piece.back() == '\\') {
        piece.pop_back();
        joined += piece;
        continued = true;
        continue;
      }
      joined += piece;
      continued = false;
      statement(joined, first, line);
      joined.clear();
    }
    if (continued) fail(first, "", "the last line ends in '\\', which joins it to a line that is not there");
    if (!open_.empty()) fail(open_line_, open_, "subsection '" + open_ + "' is never closed by 'end'");
    return std::move(result_);
  }

private:
  [[noreturn]] void fail(unsigned int line, const std::string& entry, const std::string& message) const {
    throw InputError(name_, line, entry, message);
  }

  void statement(std::string line, unsigned int first, unsigned int last) {
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    std::replace(line.begin(), line.end(), '\t', ' ');
    line = trim(line);
    if (line.empty()) return;

    if (starts_with(line, "subsection ") || starts_with(line, "SUBSECTION ")) {
      const std::string subsection = trim(line.substr(std::string("subsection").size() + 1));
      if (!open_.empty())
        fail(first, open_ + "/" + subsection,
             "unknown subsection '" + open_ + "/" + subsection +
                 "': the subsections of a silo deck do not nest (missing 'end' after '" + open_ + "'?)");
      if (!schema_.has_subsection(subsection)) {
        const std::string guess = closest(subsection, schema_.subsections());
        fail(first, subsection,
             "unknown subsection '" + subsection + "'" +
                 (guess.empty() ? "; the subsections are " + join(schema_.subsections(), ", ")
                                : " (did you mean '" + guess + "'?)"));
      }
      open_ = subsection;
      open_line_ = first;
      result_.statements.push_back({first, last, subsection});
    } else if (starts_with(line, "end") || starts_with(line, "END")) {
      if (!trim(line.substr(3)).empty()) fail(first, open_, "unexpected text after 'end': '" + line + "'");
      if (open_.empty()) fail(first, "", "'end' without an open subsection");
      result_.statements.push_back({first, last, open_});
      open_.clear();
    } else if (starts_with(line, "set ") || starts_with(line, "SET ")) {
      const std::string rest = line.substr(4);
      const auto equals = rest.find('=');
      if (equals == std::string::npos)
        fail(first, "", "cannot read '" + line + "': expected 'set NAME = VALUE'");
      const std::string entry = trim(rest.substr(0, equals));
      const std::string value = trim(rest.substr(equals + 1));
      if (open_.empty())
        fail(first, entry,
             "entry outside any subsection; every entry belongs in one of " +
                 join(schema_.subsections(), ", "));
      const std::string key = open_ + "/" + entry;
      const EntrySpec* spec = schema_.find(key);
      if (spec == nullptr) {
        const auto names = schema_.entries_of(open_);
        const std::string guess = closest(entry, names);
        fail(first, key,
             "unknown entry '" + entry + "' in subsection '" + open_ + "'" +
                 (guess.empty() ? "; its entries are " + join(names, ", ")
                                : " (did you mean '" + guess + "'?)"));
      }
      if (!spec->pattern->match(value)) {
        std::string message = "value '" + value + "' is not " + spec->expected;
        if (!spec->unit.empty() && spec->unit != "-") message += " (" + spec->unit + ")";
        fail(first, key, message);
      }
      const auto previous = result_.set_lines.find(key);
      if (previous != result_.set_lines.end())
        fail(first, key,
             "set twice (first on line " + std::to_string(previous->second) + "); keep one of them");
      result_.set_lines.emplace(key, first);
      result_.statements.push_back({first, last, key});
    } else if (starts_with(line, "include ") || starts_with(line, "INCLUDE ")) {
      fail(first, "",
           "'include' is not supported: a case deck must hold every entry it sets, so that the "
           "run records exactly what it read");
    } else {
      fail(first, open_,
           "cannot read '" + line + "': expected 'subsection NAME', 'set NAME = VALUE' or 'end'");
    }
  }

  const Schema& schema_;
  const std::string& name_;
  DeckScan result_;
  std::string open_;  ///< the open subsection ("" at the top level)
  unsigned int open_line_ = 0;
};

/// An error deal.II's own parser raised (which the scan should have caught first), with the line
/// mapped back to the statement and its entry.
InputError translate(const dealii::ExceptionBase& e, const std::string& name, const DeckScan& scan) {
  std::ostringstream info;
  e.print_info(info);
  // deal.II indents and wraps its message: make it one line.
  std::string text;
  for (const char ch : info.str()) {
    if (std::isspace(static_cast<unsigned char>(ch))) {
      if (!text.empty() && text.back() != ' ') text += ' ';
    } else {
      text += ch;
    }
  }
  text = trim(text);
  // "Line <N> of file <F>: ..." (ExcNoSubsection drops the '>' after the file name).
  unsigned int line = 0;
  if (starts_with(text, "Line <")) {
    std::size_t at = 6;
    while (at < text.size() && std::isdigit(static_cast<unsigned char>(text[at]))) {
      line = line * 10 + static_cast<unsigned int>(text[at] - '0');
      ++at;
    }
    const std::string marker = "of file <" + name;
    std::size_t rest = text.find(marker, at);
    if (rest != std::string::npos) {
      rest += marker.size();
      if (rest < text.size() && text[rest] == '>') ++rest;
      if (rest < text.size() && text[rest] == ':') ++rest;
      text = trim(text.substr(rest));
    }
  }
  std::string entry;
  for (const auto& s : scan.statements) {
    if (line >= s.first_line && line <= s.last_line) {
      line = s.first_line;
      entry = s.key;
      break;
    }
  }
  return InputError(name, line, entry, text);
}

// ---------------------------------------------------------------------------------------------
// Checks a pattern cannot express
// ---------------------------------------------------------------------------------------------

class Checker {
public:
  Checker(const ParameterHandler& prm, const Schema& schema, const DeckScan& scan, const std::string& name)
      : prm_(prm), schema_(schema), scan_(scan), name_(name) {}

  /// The value as written (or the default), quoted: "'0.04'" or "'0.04' (default)".
  std::string shown(const std::string& key) const {
    return "'" + raw(key) + "'" + (scan_.is_set(key) ? "" : " (default)");
  }
  /// Another entry, for a message about two: "'Geometry/Orifice diameter' = '0.04' (line 7)".
  std::string other(const std::string& key) const {
    const unsigned int line = scan_.line_of(key);
    return "'" + key + "' = '" + raw(key) + "'" +
           (line > 0 ? " (line " + std::to_string(line) + ")" : " (default)");
  }

  [[noreturn]] void fail(const std::string& key, const std::string& message) const {
    throw InputError(name_, scan_.line_of(key), key, message);
  }

  /// A violation between two entries: blames `primary`, unless only `secondary` was written in
  /// the deck, in which case the written line is the one to point at.
  [[noreturn]] void fail_pair(const std::string& primary, const std::string& primary_message,
                              const std::string& secondary, const std::string& secondary_message) const {
    if (!scan_.is_set(primary) && scan_.is_set(secondary)) fail(secondary, secondary_message);
    fail(primary, primary_message);
  }

  double real(const std::string& key) const { return prm_.get_double(split(key), leaf(key)); }

  void positive(const std::string& key) const {
    if (!(real(key) > 0.0)) fail(key, "value " + shown(key) + " must be > 0" + unit_suffix(key));
  }

  /// For a fraction whose pattern admits [0, 1]: 1 itself is refused, with the reason.
  void below_one(const std::string& key, const std::string& why) const {
    if (!(real(key) < 1.0)) fail(key, "value " + shown(key) + " must be below 1 (" + why + ")");
  }

  std::string unit_suffix(const std::string& key) const {
    const std::string& unit = schema_.unit_of(key);
    return unit.empty() || unit == "-" ? std::string() : " " + unit;
  }

private:
  static std::vector<std::string> split(const std::string& key) { return {key.substr(0, key.find('/'))}; }
  static std::string leaf(const std::string& key) { return key.substr(key.find('/') + 1); }
  std::string raw(const std::string& key) const { return prm_.get(split(key), leaf(key)); }

  const ParameterHandler& prm_;
  const Schema& schema_;
  const DeckScan& scan_;
  const std::string& name_;
};

void check_interaction(const Checker& c, const std::string& subsection) {
  const std::string key = subsection + "/Restitution";
  const double e = c.real(key);
  if (!(e > 0.0 && e <= 1.0))
    c.fail(key, "value " + c.shown(key) + " must be in (0, 1]: 0 would make the contact damping infinite");
}

void check_poisson(const Checker& c, const std::string& key) {
  const double nu = c.real(key);
  if (!(nu > -1.0 && nu < 0.5))
    c.fail(key, "value " + c.shown(key) +
                    " must be strictly between -1 and 0.5 (0.5 is incompressible: no Hertz "
                    "stiffness can be formed)");
}

enum class Bound { strict, or_equal };

/// `smaller` must be below `factor` times `larger` (factor 0.5: below a radius given as diameter).
/// The `what_*` phrases lead into the other entry's "'Key' = 'value' (line N)".
void check_below(const Checker& c, const std::string& smaller, const std::string& larger, double factor,
                 Bound bound, const std::string& what_smaller, const std::string& what_larger) {
  const double a = c.real(smaller);
  const double b = factor * c.real(larger);
  if (bound == Bound::strict ? a < b : a <= b) return;
  const std::string relation = bound == Bound::strict ? "smaller than " : "at most ";
  const std::string inverse = bound == Bound::strict ? "larger than " : "at least ";
  c.fail_pair(smaller, "value " + c.shown(smaller) + " must be " + relation + what_larger + c.other(larger),
              larger, "value " + c.shown(larger) + " must be " + inverse + what_smaller + c.other(smaller));
}

std::filesystem::path resolve_wall_mesh(const std::string& value, const std::filesystem::path& base_dir) {
  std::filesystem::path p(value);
  if (p.is_relative() && !base_dir.empty()) p = base_dir / p;
  return p.lexically_normal();
}

void check_case(const Checker& c, const CaseParameters& p, const std::filesystem::path& base_dir) {
  // Run
  c.positive("Run/Progress interval");

  // Geometry
  c.positive("Geometry/Barrel inner diameter");
  c.positive("Geometry/Barrel height");
  c.positive("Geometry/Orifice diameter");
  check_below(c, "Geometry/Orifice diameter", "Geometry/Barrel inner diameter", 1.0, Bound::strict,
              "the orifice diameter, ", "the barrel inner diameter, ");
  {
    const std::string key = "Geometry/Hopper angle";
    const double a = c.real(key);
    if (!(a > 0.0 && a < 90.0))
      c.fail(key,
             "value " + c.shown(key) + " must be strictly between 0 and 90 deg (0 or 90 is no cone at all)");
  }
  for (const char* key : {"Geometry/Barrel wall thickness", "Geometry/Hopper wall thickness"}) {
    c.positive(key);
    check_below(c, key, "Geometry/Barrel inner diameter", 0.5, Bound::strict, "twice the wall thickness, ",
                "the barrel radius, half of ");
  }
  c.positive("Geometry/Wall mesh length unit");
  if (p.geometry.wall_mesh != "generated") {
    const std::string key = "Geometry/Wall mesh";
    const auto file = resolve_wall_mesh(p.geometry.wall_mesh, base_dir);
    std::error_code error;
    const std::string where =
        file.string() == p.geometry.wall_mesh ? "" : " (looked for '" + file.string() + "')";
    if (!std::filesystem::exists(file, error))
      c.fail(key, "file '" + p.geometry.wall_mesh + "' does not exist" + where +
                      "; give an STL (.stl) or Gmsh (.msh) file, or 'generated'");
    if (!std::filesystem::is_regular_file(file, error))
      c.fail(key, "'" + p.geometry.wall_mesh + "' is not a regular file" + where);
    // Read it now, so that a malformed mesh or an unknown region name fails before any work.
    try {
      dem::SurfaceTriangulation surface =
          dem::read_wall_surface(file.string(), p.geometry.wall_mesh_length_unit_m);
      if (surface.triangles.empty()) c.fail(key, "'" + file.string() + "' holds no triangles");
      geometry::assign_wall_regions(surface, silo_geometry(p));
    } catch (const std::exception& e) {
      if (dynamic_cast<const InputError*>(&e) != nullptr) throw;
      c.fail(key, e.what());
    }
  }

  // Bean
  for (const char* key : {"Bean/Diameter", "Bean/Length", "Bean/Width", "Bean/Thickness", "Bean/Density",
                          "Bean/Young's modulus"})
    c.positive(key);
  check_poisson(c, "Bean/Poisson's ratio");
  if (p.bean.shape == "clump") {
    // The clump is laid out along its length: the length is the largest dimension.
    check_below(c, "Bean/Width", "Bean/Length", 1.0, Bound::or_equal, "the width, ", "the length, ");
    check_below(c, "Bean/Thickness", "Bean/Length", 1.0, Bound::or_equal, "the thickness, ", "the length, ");
    check_below(c, "Bean/Length", "Geometry/Orifice diameter", 1.0, Bound::strict, "the bean length, ",
                "the orifice diameter, ");
  } else {
    check_below(c, "Bean/Diameter", "Geometry/Orifice diameter", 1.0, Bound::strict, "the bean diameter, ",
                "the orifice diameter, ");
  }

  // Wall material
  c.positive("Wall material/Density");
  c.positive("Wall material/Young's modulus");
  check_poisson(c, "Wall material/Poisson's ratio");

  // Interactions
  check_interaction(c, "Particle-particle");
  check_interaction(c, "Particle-wall");

  // Integration
  c.positive("Integration/Time step");
  if (p.integration.reduced_youngs_modulus_Pa > p.bean.youngs_modulus_Pa) {
    const std::string reduced = "Integration/Reduced Young's modulus";
    const std::string measured = "Bean/Young's modulus";
    c.fail_pair(reduced,
                "value " + c.shown(reduced) + " must not exceed the bean's measured modulus, " +
                    c.other(measured) + " (0 uses the measured one)",
                measured,
                "value " + c.shown(measured) + " is below the reduced modulus, " + c.other(reduced) +
                    "; a reduced modulus must not exceed the measured one");
  }
  c.positive("Integration/Gravity");
  c.positive("Integration/Verlet skin");

  // Procedure
  if (p.procedure.fill_count == 0 && !(p.procedure.fill_mass_kg > 0.0))
    c.fail_pair(
        "Procedure/Fill mass",
        "value " + c.shown("Procedure/Fill mass") + " must be > 0 kg when " + c.other("Procedure/Fill count"),
        "Procedure/Fill count",
        "value " + c.shown("Procedure/Fill count") + " must be > 0 when " + c.other("Procedure/Fill mass"));
  c.positive("Procedure/Insertion rate");
  c.positive("Procedure/Settled kinetic energy");
  c.positive("Procedure/Maximum settle time");
  if (p.procedure.gate == "slide") c.positive("Procedure/Gate speed");
  c.positive("Procedure/Maximum discharge time");
  c.positive("Procedure/Jam time");
  c.below_one("Procedure/Empty fraction", "1 would end before any discharge");
  c.below_one("Procedure/Jam residue fraction", "1 would call every jam a residue");

  // Output (a snapshot interval of 0 turns snapshots off; the pattern already excludes < 0)
  c.positive("Output/Load cell interval");
  c.positive("Output/Sensor interval");
  c.positive("Output/Wall load window");
  c.positive("Output/Profile band height");

  // Shell model
  {
    const std::string key = "Shell model/Circumferential cells";
    if (p.shell_model.circumferential_cells % 4 != 0)
      c.fail(key,
             "value " + c.shown(key) + " must be a multiple of 4 (the supports sit at 0, 90 and 180 deg)");
  }

  // Silo loads
  for (const char* key : {"Silo loads/Bulk unit weight", "Silo loads/Lateral pressure ratio",
                          "Silo loads/Wall friction barrel", "Silo loads/Wall friction hopper"})
    c.positive(key);

  // Wall check
  for (const char* key :
       {"Wall check/Allowable stress", "Wall check/Deflection limit", "Wall check/Required LBA factor",
        "Wall check/Envelope window", "Wall check/Envelope patch size", "Wall check/Geometry tolerance"})
    c.positive(key);
}

CaseParameters parse_deck(const std::string& text, const std::string& name,
                          const std::filesystem::path& base_dir) {
  ParameterHandler prm;
  Schema schema(prm);
  declare_all(schema);

  const DeckScan scan = Scanner(schema, name).scan(text);

  try {
    std::istringstream in(text);
    // The istream overload, so that deal.II's own messages carry `name` too
    // (parse_input_from_string's second argument is `last_line`, not a file name).
    prm.parse_input(in, name);
  } catch (const dealii::ExceptionBase& e) {
    throw translate(e, name, scan);
  } catch (const std::exception& e) {
    throw InputError(name, 0, "", e.what());
  }

  CaseParameters result;
  result.source = name;
  parse_all(prm, result);
  check_case(Checker(prm, schema, scan, name), result, base_dir);
  if (result.geometry.wall_mesh != "generated")
    result.geometry.wall_mesh = resolve_wall_mesh(result.geometry.wall_mesh, base_dir).string();

  std::ostringstream json;
  prm.print_parameters(json, ParameterHandler::ShortJSON);
  result.as_parsed = nlohmann::json::parse(json.str());
  return result;
}

}  // namespace

double gate_travel_m(const geometry::SiloGeometry& geometry) {
  return 1.5 * geometry.orifice_diameter_m + 0.01;
}

double gate_opening_duration_s(const CaseParameters& params) {
  if (params.procedure.gate != "slide") return 0.0;
  return gate_travel_m(silo_geometry(params)) / params.procedure.gate_speed_m_s;
}

geometry::SiloGeometry silo_geometry(const CaseParameters& params) {
  const auto& g = params.geometry;
  geometry::SiloGeometry geo;
  geo.barrel_inner_diameter_m = g.barrel_inner_diameter_m;
  geo.barrel_height_m = g.barrel_height_m;
  geo.hopper_angle_to_horizontal_deg =
      g.hopper_angle_convention == "half-angle from vertical"
          ? geometry::angle_to_horizontal_from_half_angle_deg(g.hopper_angle_deg)
          : g.hopper_angle_deg;
  geo.orifice_diameter_m = g.orifice_diameter_m;
  geo.barrel_wall_thickness_m = g.barrel_wall_thickness_m;
  geo.hopper_wall_thickness_m = g.hopper_wall_thickness_m;
  geometry::validate(geo);
  return geo;
}

CaseParameters parse_case_file(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code error;
  if (!fs::exists(path, error)) throw InputError(path, 0, "", "no such deck file");
  if (fs::is_directory(path, error)) throw InputError(path, 0, "", "is a folder, not a deck file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "cannot open the deck file for reading");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path, 0, "", "cannot read the deck file");
  return parse_deck(text.str(), path, fs::path(path).parent_path());
}

CaseParameters parse_case_text(const std::string& text, const std::string& name) {
  return parse_deck(text, name, std::filesystem::path());
}

void print_parameter_template(std::ostream& out) {
  ParameterHandler prm;
  Schema schema(prm);
  declare_all(schema);
  out << "# Input deck of a silo case (`silo dem`): the full template, each entry at its default.\n"
         "# Format: deal.II ParameterHandler. Units are SI (m, kg, s, Pa) unless an entry says\n"
         "# otherwise (angles in deg, moisture in %). Each entry's comment gives its unit and,\n"
         "# for inputs the reference study did not measure, where the default comes from.\n"
         "#\n";
  prm.print_parameters(out, static_cast<ParameterHandler::OutputStyle>(
                                ParameterHandler::PRM | ParameterHandler::KeepDeclarationOrder));
}

}  // namespace silo::app
