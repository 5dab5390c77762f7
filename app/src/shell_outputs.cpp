#include "silo/app/shell_outputs.hpp"

#include "silo/app/atomic_file.hpp"

#include <cctype>

namespace silo::app {

fem::SiloShellSettings shell_settings(const CaseParameters& params) {
  fem::SiloShellSettings settings;
  settings.geometry = silo_geometry(params);
  settings.material = {params.wall_material.youngs_modulus_Pa, params.wall_material.poisson_ratio,
                       params.wall_material.density_kg_m3};
  settings.shell.degree = params.shell_model.degree;
  settings.resolution.circumferential_cells = params.shell_model.circumferential_cells;
  settings.resolution.barrel_meridional_cells = params.shell_model.barrel_meridional_cells;
  settings.resolution.hopper_meridional_cells = params.shell_model.hopper_meridional_cells;
  settings.resolution.global_refinements = params.shell_model.global_refinements;
  settings.support = fem::silo_support_from_string(params.shell_model.support);
  settings.self_weight = params.shell_model.self_weight;
  settings.gravity_m_s2 = params.integration.gravity_m_s2;
  return settings;
}

fem::SiloLoadCase en1991_load_case(const CaseParameters& params, const fem::loads::BulkSolid& solid,
                                   fem::loads::LoadCase load_case, const std::string& name) {
  fem::SiloLoadCase c;
  c.name = name;
  c.bulk_solid = solid;
  c.solid_options.load_case = load_case;
  c.solid_options.C_h = params.silo_loads.discharge_factor_C_h;
  c.solid_options.C_w = params.silo_loads.discharge_factor_C_w;
  c.solid_options.C_b = params.silo_loads.bottom_load_factor_C_b;
  c.solid_options.allow_shallow_hopper = true;
  return c;
}

std::string file_stem(const std::string& name) {
  std::string stem = name;
  for (char& c : stem)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_')) c = '_';
  return stem;
}

nlohmann::json vector_json(const dealii::Tensor<1, 3>& v) {
  return nlohmann::json::array({v[0], v[1], v[2]});
}

nlohmann::json location_json(const geometry::WallLocation& at) {
  return {{"region", at.region == geometry::WallRegion::barrel ? "barrel" : "hopper"},
          {"z_m", at.z_m},
          {"theta_deg", at.theta_deg}};
}

void write_meridian_csv(const std::filesystem::path& file, const std::vector<fem::WallPointResult>& meridian,
                        const std::string& load_case) {
  write_atomically(file, [&](std::ostream& o) {
    o << "# silo meridian theta = 0, load case " << load_case << "; z_m, r_m of the midsurface point;\n"
      << "# N [N/m], M [N m/m = N], stresses [Pa] in the meridional / hoop frame; u_normal_m along the "
         "outward normal\n";
    o << "z_m,r_m,region,N_meridional_N_m,N_hoop_N_m,M_meridional_N,sigma_hoop_mid_Pa,sigma_vm_inner_Pa,"
         "sigma_vm_outer_Pa,u_normal_m,M_hoop_N,sigma_meridional_inner_Pa,sigma_meridional_outer_Pa,"
         "sigma_hoop_inner_Pa,sigma_hoop_outer_Pa,z_inner_m\n";
    for (const fem::WallPointResult& w : meridian)
      o << w.midsurface_point[2] << "," << w.radius_m << ","
        << (w.location.region == geometry::WallRegion::barrel ? "barrel" : "hopper") << ","
        << w.N_meridional_N_m << "," << w.N_hoop_N_m << "," << w.M_meridional_N << "," << w.sigma_hoop_mid_Pa
        << "," << w.sigma_vm_inner_Pa << "," << w.sigma_vm_outer_Pa << "," << w.u_normal_m << ","
        << w.M_hoop_N << "," << w.sigma_meridional_inner_Pa << "," << w.sigma_meridional_outer_Pa << ","
        << w.sigma_hoop_inner_Pa << "," << w.sigma_hoop_outer_Pa << "," << w.location.z_m << "\n";
  });
}

void write_pvd(const std::filesystem::path& file,
               const std::vector<std::pair<std::string, std::string>>& datasets) {
  write_atomically(file, [&](std::ostream& o) {
    o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
    for (std::size_t i = 0; i < datasets.size(); ++i)
      o << "    <DataSet timestep=\"" << i << "\" group=\"\" part=\"0\" name=\"" << datasets[i].first
        << "\" file=\"" << datasets[i].second << "\"/>\n";
    o << "  </Collection>\n</VTKFile>\n";
  });
}

}  // namespace silo::app
