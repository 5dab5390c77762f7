#include "silo/app/report.hpp"

#include "silo/app/atomic_file.hpp"
#include "silo/app/figures.hpp"
#include "silo/app/json_fields.hpp"
#include "silo/app/shell_outputs.hpp"
#include "silo/geometry/silo_geometry.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace silo::app {

namespace {

namespace fs = std::filesystem;

std::string number(double v, int digits = 4) {
  if (!std::isfinite(v)) return "&ndash;";
  std::ostringstream s;
  s << std::setprecision(digits) << v;
  return s.str();
}

using json_fields::count;
using json_fields::flag;
using json_fields::num;
using json_fields::str;

}  // namespace

std::string html_escape(const std::string& text) {
  std::string out;
  for (char c : text) switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  return out;
}

std::string figure_html(const Figure& f, const std::string& id_prefix) {
  std::ostringstream h;
  h << "<figure id=\"" << id_prefix << f.id << "\">\n";
  if (!f.svg.empty())
    h << f.svg << "\n";
  else
    h << "<p class=\"note\">" << html_escape(f.error) << "</p>\n";
  h << "<figcaption>" << html_escape(f.caption) << "</figcaption>\n</figure>\n";
  return h.str();
}

ReportOutcome write_report(const ReportInput& in, const fs::path& directory) {
  ReportOutcome outcome;
  const nlohmann::json& s = *in.summary;
  const nlohmann::json& dem = s["dem"];
  const std::vector<coupling::CaseAssessment>& results = *in.results;
  const fs::path plots = directory / "plots";
  fs::create_directories(plots);
  const double t_open = num(dem, "open_time_s");
  const double z_t = silo_geometry(*in.params).transition_z_m();

  // ---- the figures ----
  std::vector<Figure> figures;
  FigureDrawer drawer(plots);
  const auto figure = [&](const std::string& id, const std::string& caption, const std::string& data_text,
                          const std::string& script_body) {
    figures.push_back(drawer.draw(id, caption, data_text, script_body));
  };

  {  // The mass profile.
    std::ostringstream d;
    d << "# t_since_opening_s,discharged_kg\n";
    const auto& t = (*in.load_cell)["time_s"];
    const auto& m = (*in.load_cell)["discharged_kg"];
    for (std::size_t r = 0; r < t.size(); ++r)
      d << std::setprecision(8) << t[r] << "," << m[r]
        << "\n";  // the load cell's clock starts at the opening
    std::ostringstream p;
    p << "set xlabel 'time since the gate opened [s]'\nset ylabel 'discharged mass [kg]'\nset key inside "
         "left top\n"
      << "plot data using 1:2 with lines lw 2 title 'load cell (flow rate "
      << number(num(dem, "flow_rate_kg_s")) << " kg/s)'\n";
    figure("mass_profile", "The load cell: discharged mass against time since the gate opened.", d.str(),
           p.str());
  }
  {  // The sensors against time.
    std::ostringstream d;
    const coupling::NumericTable& t = *in.sensors;
    d << "# time_s";
    for (const SensorMean& m : in.sensor_means) d << "," << m.name << "_Pa";
    d << "\n";
    const auto& time = t["time_s"];
    std::vector<const std::vector<double>*> columns;
    for (const SensorMean& m : in.sensor_means) columns.push_back(&t[m.name + "_Pa"]);
    for (std::size_t r = 0; r < time.size(); ++r) {
      d << std::setprecision(8) << time[r];
      for (const auto* c : columns) d << "," << (*c)[r];
      d << "\n";
    }
    std::ostringstream p;
    p << "set xlabel 'simulated time [s]'\nset ylabel 'mean normal wall pressure [Pa]'\n"
      << "set arrow from " << t_open << ", graph 0 to " << t_open << ", graph 1 nohead dt 2 lc rgb 'gray40'\n"
      << "set label 'gate opens' at " << t_open << ", graph 0.95 offset 0.5,0 textcolor rgb 'gray40'\nplot ";
    for (std::size_t i = 0; i < in.sensor_means.size(); ++i)
      p << (i ? ", " : "") << "data using 1:" << i + 2 << " with lines title '" << in.sensor_means[i].name
        << " (z " << number(in.sensor_means[i].z_m, 3) << " m)'";
    p << "\n";
    figure("sensors",
           "The wall pressure sensors A-E against time (each sample the mean over the sensor interval).",
           d.str(), p.str());
  }
  {  // Pressure against height.
    const auto& profiles = *in.profiles;
    std::ostringstream d;
    d << "# z_mid_m";
    for (const auto& a : results) d << "," << a.name << "_normal_Pa";
    d << "\n";
    for (std::size_t r = 0; r < profiles.front().size(); ++r) {
      const ProfileRow& row = profiles.front()[r];
      d << std::setprecision(8) << 0.5 * (row.z_bottom_m + row.z_top_m);
      for (const auto& prof : profiles) d << "," << prof[r].normal_Pa;
      d << "\n";
    }
    std::ostringstream p;
    p << "set xlabel 'normal wall pressure [Pa]'\nset ylabel 'height above the orifice [m]'\nset key inside "
         "right top\n"
      << "set arrow from graph 0, first " << z_t << " to graph 1, first " << z_t
      << " nohead dt 3 lc rgb 'gray40'\nset label 'transition' at graph 0.02, first " << z_t
      << " offset 0,0.6 textcolor rgb 'gray40'\nplot ";
    for (std::size_t i = 0; i < results.size(); ++i) {
      const bool code = results[i].source != "DEM";
      p << (i ? ", " : "") << "data using " << i + 2 << ":1 with "
        << (code ? "lines dt 2 lw 2" : "linespoints pt 7 ps 0.5") << " title '" << results[i].name << "'";
    }
    p << "\n";
    figure(
        "pressure_height",
        "Normal wall pressure against height for every load case: the DEM cases by bands of the transferred "
        "loads, the EN 1991-4 style curves (dashed) with the bulk unit weight, K and wall friction of the "
        "DEM "
        "bed.",
        d.str(), p.str());
  }
  const auto meridian_figure = [&](const std::string& id, const std::string& ylabel,
                                   const std::string& caption, double (*value)(const fem::WallPointResult&)) {
    std::ostringstream d;
    d << "# one block per load case: z_m,value\n";
    for (const auto& a : results) {
      d << "# " << a.name << "\n";
      for (const fem::WallPointResult& w : a.meridian)
        d << std::setprecision(8) << w.midsurface_point[2] << "," << value(w) << "\n";
      d << "\n\n";
    }
    std::ostringstream p;
    p << "set xlabel 'height of the midsurface point [m]'\nset ylabel '" << ylabel << "'\nplot ";
    for (std::size_t i = 0; i < results.size(); ++i)
      p << (i ? ", " : "") << "data index " << i << " using 1:2 with lines lw 2"
        << (results[i].source != "DEM" ? " dt 2" : "") << " title '" << results[i].name << "'";
    p << "\n";
    figure(id, caption, d.str(), p.str());
  };
  meridian_figure("hoop_stress", "hoop stress, mid-surface [Pa]",
                  "Hoop stress (membrane part) along the meridian theta = 0, every load case.",
                  [](const fem::WallPointResult& w) { return w.sigma_hoop_mid_Pa; });
  meridian_figure(
      "meridional_stress", "meridional stress, inner face [Pa]",
      "Meridional stress on the inner face along the meridian theta = 0 (bending at the transition "
      "shows here).",
      [](const fem::WallPointResult& w) { return w.sigma_meridional_inner_Pa; });
  meridian_figure("deflection", "normal deflection [m]",
                  "Deflection along the outward normal along the meridian theta = 0.",
                  [](const fem::WallPointResult& w) { return w.u_normal_m; });

  // ---- the page ----
  std::ostringstream h;
  const bool safe = str(s, "verdict") == "SAFE";
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>silo wall check: "
    << html_escape(in.params->source) << "</title>\n<style>\n"
    << "body{font-family:sans-serif;max-width:980px;margin:2em auto;padding:0 1em;color:#222}\n"
    << "table{border-collapse:collapse;margin:0.5em 0}td,th{border:1px solid #bbb;padding:3px "
       "8px;text-align:right}\n"
    << "th{background:#eee}td.l,th.l{text-align:left}.verdict{font-size:1.4em;padding:0.5em "
       "1em;border-radius:4px;"
       "display:inline-block}\n"
    << ".safe{background:#d8f0d8;border:2px solid #3a3}.unsafe{background:#f6d6d6;border:2px solid #c33}\n"
    << "figure{margin:1em 0}figcaption{font-size:0.9em;color:#444}.note{background:#fff6d6;padding:0.5em}\n"
    << "</style>\n</head>\n<body>\n";
  h << "<h1>Wall check of " << html_escape(in.params->source) << "</h1>\n";
  if (in.quick_preset)
    h << "<p class=\"note\">Reduced charge: " << count(dem, "n_particles")
      << " beans (Procedure/Fill count), not the study's 7 kg. The bed is shallower than the real one, so "
         "its "
         "wall pressures are lower; <code>silo run --full</code> runs the reference case with the full "
         "charge.</p>\n";
  h << "<p class=\"verdict " << (safe ? "safe" : "unsafe") << "\" id=\"verdict\">"
    << (safe ? "SAFE" : "NOT SAFE") << "</p>\n<p>Governing: load case <b>"
    << html_escape(str(s, "governing_load_case")) << "</b>, " << html_escape(str(s, "governing_criterion"))
    << ", utilization <b>" << number(num(s, "utilization"), 3) << "</b> at "
    << str(s["governing_location"], "region") << " z = " << number(num(s["governing_location"], "z_m"), 4)
    << " m, theta = " << number(num(s["governing_location"], "theta_deg"), 4) << " deg.</p>\n";
  h << "<p>Flow pattern: <b id=\"flow-pattern\">" << str(s, "flow_pattern") << " flow</b>: the mean wall "
    << "pressure of the steady discharge peaks on sensor <b>" << str(s, "peak_pressure_sensor")
    << "</b> (z = " << number(num(s, "peak_pressure_z_m"), 3) << " m, " << number(num(s, "peak_pressure_Pa"))
    << " Pa); MFI " << (s["mfi"].is_number() ? number(s["mfi"].get<double>(), 3) : std::string("&ndash;"))
    << " (above 0.3 reads as mass flow). The rule: " << html_escape(str(s, "flow_pattern_rule")) << ".</p>\n";
  {
    const nlohmann::json& at = s["peak_location"];
    const bool peak_safe = str(at, "verdict") == "SAFE";
    h << "<p>The wall where the pressure peaks (sensor " << str(at, "sensor")
      << "'s band, s = " << number(at["meridional_band_m"][0].get<double>(), 3) << " to "
      << number(at["meridional_band_m"][1].get<double>(), 3)
      << " m along the wall from the orifice ring, all "
      << "around): <b id=\"peak-location\">" << (peak_safe ? "SAFE" : "NOT SAFE") << "</b>, utilization <b>"
      << number(num(at, "utilization"), 3) << "</b> (" << html_escape(str(at, "governing_load_case")) << ", "
      << html_escape(str(at, "governing_criterion")) << " at " << str(at["governing_location"], "region")
      << " z = " << number(num(at["governing_location"], "z_m"), 4)
      << " m, theta = " << number(num(at["governing_location"], "theta_deg"), 4)
      << " deg; von Mises, tension and deflection, the buckling factor being the whole shell's).</p>\n";
  }

  h << "<h2>The case</h2>\n<table>\n";
  const auto row = [&](const std::string& k, const std::string& v) {
    h << "<tr><th class=\"l\">" << k << "</th><td class=\"l\">" << v << "</td></tr>\n";
  };
  const CaseParameters& p = *in.params;
  row("deck", html_escape(p.source));
  row("silo", "barrel " + number(p.geometry.barrel_inner_diameter_m * 1e3) + " mm inner diameter, " +
                  number(p.geometry.barrel_height_m * 1e3) + " mm high; hopper " +
                  number(p.geometry.hopper_angle_deg) + " deg (" +
                  html_escape(p.geometry.hopper_angle_convention) + "); orifice " +
                  number(p.geometry.orifice_diameter_m * 1e3) + " mm; walls " +
                  number(p.geometry.barrel_wall_thickness_m * 1e3) + " / " +
                  number(p.geometry.hopper_wall_thickness_m * 1e3) + " mm");
  row("wall", "E " + number(p.wall_material.youngs_modulus_Pa) + " Pa, nu " +
                  number(p.wall_material.poisson_ratio) + ", support: " + html_escape(p.shell_model.support) +
                  ", shell degree " + std::to_string(p.shell_model.degree) + ", " +
                  std::to_string(count(s["shell"], "n_cells")) + " cells, " +
                  std::to_string(count(s["shell"], "n_dofs")) + " DoFs");
  row("beans", number(p.bean.moisture_content_pct) + " % moisture, " + html_escape(p.bean.shape) + ", " +
                   std::to_string(count(dem, "n_particles")) + " beans, " +
                   number(num(dem, "charged_mass_kg")) + " kg");
  {
    // The wall-clock of the run: the DEM's (summed over its segments, if it was resumed) and the check's.
    const double dem_clock = num(dem, "wall_clock_s"), check_clock = num(s, "wall_check_wall_clock_s");
    const long segments = count(dem, "run_segments");
    row("wall-clock",
        "DEM " + number(dem_clock, 4) + " s" +
            (segments > 1 ? " over " + std::to_string(segments) + " run segments" : std::string()) +
            (in.dem_threads > 0 ? " on " + std::to_string(in.dem_threads) + " thread(s)" : std::string()) +
            "; wall check " + number(check_clock, 3) + " s (shell solves, LBA, mesh sensitivity)");
  }
  row("allowables", "stress " + number(num(s["limits"], "allowable_stress_Pa")) + " Pa; deflection " +
                        number(num(s["limits"], "deflection_limit_m")) + " m; LBA factor at least " +
                        number(num(s["limits"], "required_lba_factor")));
  h << "</table>\n<details><summary>Every parameter of the deck</summary>\n<table>\n";
  for (const auto& [sub, entries] : p.as_parsed.items())
    for (const auto& [k, v] : entries.items())
      h << "<tr><td class=\"l\">" << html_escape(sub) << "</td><td class=\"l\">" << html_escape(k)
        << "</td><td class=\"l\">" << html_escape(v.is_string() ? v.get<std::string>() : v.dump())
        << "</td></tr>\n";
  h << "</table>\n</details>\n";

  h << "<h2>The discharge</h2>\n<table>\n";
  const auto dem_row = [&](const std::string& k, const std::string& key, const std::string& unit) {
    row(k,
        dem.contains(key) && dem[key].is_number() ? number(dem[key].get<double>()) + " " + unit : "&ndash;");
  };
  dem_row("flow rate (20-80 % of the discharged mass)", "flow_rate_kg_s", "kg/s");
  dem_row("discharge time", "discharge_time_s", "s");
  dem_row("mass flow index", "mfi", "");
  row("jammed", flag(dem, "jammed") ? "yes" : "no");
  row("bulk density at rest",
      dem.contains("rest") ? number(num(dem["rest"], "bulk_density_kg_m3")) + " kg/m3" : "&ndash;");
  h << "</table>\n";

  const auto put_figure = [&](const Figure& f) { h << figure_html(f, "fig-"); };
  put_figure(figures[0]);
  put_figure(figures[1]);
  h << "<h3>Sensor means over the steady discharge</h3>\n<table><tr><th>sensor</th><th>region</th><th>z "
       "[m]</th>"
       "<th>mean [Pa]</th></tr>\n";
  for (const SensorMean& m : in.sensor_means)
    h << "<tr><td>" << m.name << "</td><td>" << m.region << "</td><td>" << number(m.z_m, 3) << "</td><td>"
      << number(m.mean_Pa) << "</td></tr>\n";
  h << "</table>\n";

  h << "<h2>Load cases</h2>\n<table>\n<tr><th class=\"l\">load case</th><th class=\"l\">source</th><th>max "
       "von Mises "
       "[Pa]</th><th>max principal [Pa]</th><th>max deflection [m]</th><th>LBA "
       "factor</th><th>utilization</th>"
       "<th class=\"l\">governing</th><th class=\"l\">verdict</th><th>utilization at sensor "
    << str(s["peak_location"], "sensor") << "</th></tr>\n";
  for (const auto& a : results)
    h << "<tr><td class=\"l\">" << html_escape(a.name) << "</td><td class=\"l\">" << a.source << "</td><td>"
      << number(a.shell.max_von_mises_Pa.value) << "</td><td>" << number(a.shell.max_principal_Pa.value)
      << "</td><td>" << number(a.shell.max_deflection_m.value) << "</td><td>"
      << (a.shell.lba_factor ? number(*a.shell.lba_factor) : std::string("&ndash;")) << "</td><td>"
      << number(a.utilization, 3) << "</td><td class=\"l\">" << html_escape(a.governing) << " at "
      << (a.governing_at.region == geometry::WallRegion::barrel ? "barrel" : "hopper") << " z "
      << number(a.governing_at.z_m, 3) << " m, " << number(a.governing_at.theta_deg, 3)
      << " deg</td><td class=\"l\">" << (a.safe ? "SAFE" : "NOT SAFE") << "</td><td>"
      << (a.zone ? number(a.zone->utilization, 3) : std::string("&ndash;")) << "</td></tr>\n";
  h << "</table>\n<ul>\n";
  for (const auto& a : results)
    h << "<li><b>" << html_escape(a.name) << "</b>: " << html_escape(a.description) << "</li>\n";
  h << "</ul>\n";
  const nlohmann::json& solid = s["en1991_solid"];
  h << "<p>EN 1991-4 style loads of the same beans: unit weight " << number(num(solid, "unit_weight_N_m3"))
    << " N/m3 (" << html_escape(str(solid, "unit_weight_source")) << "); K "
    << number(num(solid, "lateral_pressure_ratio_K"), 3) << " ("
    << html_escape(str(solid, "lateral_pressure_ratio_source")) << "); wall friction barrel "
    << number(num(solid, "wall_friction_barrel"), 3) << ", hopper "
    << number(num(solid, "wall_friction_hopper"), 3) << " ("
    << html_escape(str(solid, "wall_friction_source")) << "); internal friction angle "
    << number(num(solid, "internal_friction_angle_deg")) << " deg ("
    << html_escape(str(solid, "internal_friction_source"))
    << "). Reference loads, not a compliance claim: no patch loads, no eccentric discharge.</p>\n";
  for (std::size_t i = 2; i < figures.size(); ++i) put_figure(figures[i]);

  h << "<h2>Checks</h2>\n<table>\n";
  const nlohmann::json& c = s["checks"];
  const auto check_row = [&](const std::string& k, const nlohmann::json& v, const std::string& what) {
    h << "<tr><th class=\"l\">" << k << "</th><td>"
      << (v.is_number() ? number(v.get<double>(), 3) : std::string("&ndash;")) << "</td><td class=\"l\">"
      << what << "</td></tr>\n";
  };
  check_row("force conservation", c["force_conservation_rel_error"],
            "|shell nodal force - DEM wall force| / |DEM wall force|, largest over the DEM cases");
  check_row("moment conservation", c["moment_conservation_rel_error"],
            "the same for the moment about the origin");
  check_row("vertical equilibrium of the fill", c["vertical_equilibrium_rel_error"],
            "|wall + gate vertical force + bean weight| / bean weight (" +
                number(num(c["vertical_equilibrium"], "bean_weight_N")) + " N); within 1 %: " +
                (flag(c["vertical_equilibrium"], "within_1_percent")
                     ? "yes"
                     : "<b>no</b>: the fill's loads do not carry the beans"));
  check_row("mesh sensitivity", c["mesh_sensitivity_rel"],
            "|peak von Mises stress of " + html_escape(str(c, "mesh_sensitivity_case")) +
                " on a coarser shell mesh - on this one| / on this one (" +
                html_escape(str(c, "mesh_sensitivity_coarse_mesh")) + ")");
  check_row("traction field", c["traction_field_resultant_rel_error"],
            "|integral of the L2-projected DEM traction (the VTU fields) - DEM wall force| / |DEM wall "
            "force|, largest over the DEM cases");
  {
    const nlohmann::json& g = c["gate_opening"];
    const auto at = g.find("largest_triangle_traction_at");
    const bool slid = count(g, "windows") > 0 && at != g.end() && at->is_object();
    check_row(
        "gate opening", slid ? g["largest_triangle_traction_Pa"] : nlohmann::json(),
        slid ? "largest mean normal traction [Pa] on one wall triangle over one impulse window while the "
               "sliding gate cleared the orifice (" +
                   number(num(g, "start_s"), 4) + " to " + number(num(g, "end_s"), 4) + " s; " +
                   html_escape(str(*at, "region")) + ", z = " + number(num(*at, "z_m"), 3) + " m), against " +
                   number(num(g, "largest_triangle_traction_after_Pa"), 3) +
                   " Pa after it. Left out of discharge-peak: a bean caught between the DEM's gate "
                   "(prescribed motion, it never stalls) and the orifice rim is pressed without limit, so "
                   "these are the gate model's loads, not the stored solid's"
             : "the gate vanished at the opening: no gate travel");
  }
  check_row("DEM wall to shell", c["largest_triangle_distance_m"],
            "largest distance of a DEM triangle's centroid from the shell's inner face [m]");
  const nlohmann::json& one = s["one_way_coupling"];
  h << "</table>\n<p>One-way coupling (" << html_escape(str(one, "load_case"))
    << "): the wall deflects at most " << number(num(one, "largest_wall_deflection_m")) << " m, "
    << number(num(one, "deflection_over_overlap"), 3) << " of a bean's estimated wall overlap ("
    << number(num(one, "estimated_bean_wall_overlap_m"), 3) << " m) and "
    << number(num(one, "deflection_over_diameter"), 3) << " of its diameter. "
    << html_escape(str(one, "note")) << ".</p>\n";

  h << "<h2>Files</h2>\n<ul>\n<li><a href=\"../wall/shell.pvd\">wall/shell.pvd</a>: the shell fields of "
       "every load "
       "case for ParaView (one time step per case; the DEM cases also carry the DEM loads as the "
       "L2-projected traction <code>dem_wall_traction_Pa</code>, its outward normal part "
       "<code>dem_wall_pressure_Pa</code> and its tangential size <code>dem_wall_shear_Pa</code>, per "
       "unit midsurface area):<ul>\n";
  for (const auto& a : results) {
    const std::string stem = file_stem(a.name);
    h << "<li><a href=\"../wall/" << stem << ".vtu\">wall/" << stem << ".vtu</a>, <a href=\"../wall/" << stem
      << "_meridian.csv\">meridian CSV</a></li>\n";
  }
  h << "</ul></li>\n<li><a href=\"../wall/pressure_profiles.csv\">wall/pressure_profiles.csv</a></li>\n"
    << "<li><a href=\"../summary.json\">summary.json</a>, <a "
       "href=\"../manifest.json\">manifest.json</a></li>\n"
    << "<li><a href=\"../dem/mass.csv\">dem/mass.csv</a>, <a "
       "href=\"../dem/wall_sensors.csv\">dem/wall_sensors.csv</a>, "
       "<a href=\"../dem/wall_loads.csv\">dem/wall_loads.csv</a></li>\n</ul>\n</body>\n</html>\n";

  outcome.plots = drawer.drawn();
  outcome.page = directory / "index.html";
  write_atomically(outcome.page, [&](std::ostream& o) { o << h.str(); });
  return outcome;
}

}  // namespace silo::app
