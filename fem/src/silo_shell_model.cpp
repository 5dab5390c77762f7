#include "silo/fem/silo_shell_model.hpp"

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/distributed/shared_tria.h>
#include <deal.II/dofs/dof_accessor.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_dgq.h>
#include <deal.II/grid/tria_accessor.h>
#include <deal.II/grid/tria_iterator.h>
#include <deal.II/numerics/data_component_interpretation.h>
#include <deal.II/numerics/data_out.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <utility>

namespace silo::fem {

namespace {

using silo::geometry::WallRegion;

}  // namespace

SiloSupport silo_support_from_string(const std::string& name) {
  if (name == "ring at junction") return SiloSupport::ring_at_junction;
  if (name == "top rim suspension") return SiloSupport::top_rim_suspension;
  if (name == "clamped base flange") return SiloSupport::clamped_base_flange;
  throw std::invalid_argument("unknown support '" + name +
                              "' (ring at junction | top rim suspension | clamped base flange)");
}

std::string to_string(SiloSupport support) {
  switch (support) {
    case SiloSupport::ring_at_junction:
      return "ring at junction";
    case SiloSupport::top_rim_suspension:
      return "top rim suspension";
    case SiloSupport::clamped_base_flange:
      return "clamped base flange";
  }
  return "?";
}

double von_mises(double s11, double s22, double s12) {
  return std::sqrt(std::max(0.0, s11 * s11 - s11 * s22 + s22 * s22 + 3.0 * s12 * s12));
}

double max_principal(double s11, double s22, double s12) {
  const double centre = 0.5 * (s11 + s22);
  const double radius = std::sqrt(0.25 * (s11 - s22) * (s11 - s22) + s12 * s12);
  return centre + radius;
}

SiloShellModel::SiloShellModel(const SiloShellSettings& settings, MPI_Comm communicator)
    : settings_(settings), communicator_(communicator), midsurface_(shell_midsurface(settings.geometry)) {
  const WallMaterial& m = settings.material;
  if (!(m.youngs_modulus_Pa > 0.0) || !(m.poisson_ratio > -1.0 && m.poisson_ratio < 0.5) ||
      !(m.density_kg_m3 >= 0.0))
    throw std::invalid_argument("SiloShellModel: invalid wall material");
  if (dealii::Utilities::MPI::n_mpi_processes(communicator) > 1)
    triangulation_ = std::make_unique<dealii::parallel::shared::Triangulation<2, 3>>(
        communicator, dealii::Triangulation<2, 3>::none, false,
        dealii::parallel::shared::Triangulation<2, 3>::partition_metis);
  else
    triangulation_ = std::make_unique<dealii::Triangulation<2, 3>>();
  make_shell_midsurface(settings.geometry, settings.resolution, *triangulation_);
  std::map<dealii::types::material_id, ShellMaterial> materials{
      {shell_ids::barrel, ShellMaterial{m.youngs_modulus_Pa, m.poisson_ratio,
                                        settings.geometry.barrel_wall_thickness_m, m.density_kg_m3}},
      {shell_ids::hopper, ShellMaterial{m.youngs_modulus_Pa, m.poisson_ratio,
                                        settings.geometry.hopper_wall_thickness_m, m.density_kg_m3}}};
  shell_ = std::make_unique<ReissnerMindlinShell>(*triangulation_, std::move(materials), settings.shell);
  shell_->setup_dofs();
}

void SiloShellModel::apply_supports() {
  ReissnerMindlinShell& shell = *shell_;
  shell.constraints().clear();
  // A ring support holds u_z and the circumferential displacement u . e_theta all along its ring,
  // the radial one free: that removes every rigid motion, and the horizontal loads of a
  // non-axisymmetric case (DEM wall loads, an envelope) go into the ring as shear along it rather
  // than into single points (which would put a stress singularity at each). Under an axisymmetric
  // load u . e_theta vanishes anyway, so the ring carries no horizontal force then (tested).
  switch (settings_.support) {
    case SiloSupport::ring_at_junction:
      shell.constrain_lines_with_manifold(shell_ids::crease_manifold, component_mask({2}));
      shell.constrain_circumferential_displacement(shell_ids::crease_manifold, false);
      break;
    case SiloSupport::top_rim_suspension:
      shell.constrain_boundary(shell_ids::top_rim, component_mask({2}));
      shell.constrain_circumferential_displacement(shell_ids::top_rim, true);
      break;
    case SiloSupport::clamped_base_flange:
      shell.constrain_boundary(shell_ids::orifice_rim, component_mask({0, 1, 2, 3, 4, 5}));
      break;
  }
}

void SiloShellModel::solve(const SiloLoadCase& load_case) {
  apply_supports();
  ShellLoads loads;
  if (settings_.self_weight) loads.gravity_m_s2 = dealii::Tensor<1, 3>({0.0, 0.0, -settings_.gravity_m_s2});
  hopper_class_.clear();
  const std::optional<loads::BulkSolid> solid = load_case.bulk_solid;
  const loads::LoadCaseOptions options = load_case.solid_options;
  if (solid) {
    loads::validate(*solid);
    loads::validate(options);
    const loads::HopperLoadParameters hopper =
        loads::hopper_load_parameters(settings_.geometry, *solid, options);
    hopper_class_ = hopper.hopper_class == loads::HopperClass::steep ? "steep" : "shallow";
  }
  const double pressure = load_case.pressure_Pa;
  if (pressure != 0.0 || solid) {
    const silo::geometry::SiloGeometry geometry = settings_.geometry;
    loads.traction = [geometry, solid, options, pressure](const dealii::Point<3>& x,
                                                          const dealii::Tensor<1, 3>& n,
                                                          dealii::types::material_id region) {
      // The inner-wall point on this point's fibre, and the area ratio of the two surfaces.
      const double r_mid = std::hypot(x[0], x[1]);
      double z_inner = x[2];
      if (region == shell_ids::hopper)
        z_inner +=
            0.5 * geometry.hopper_wall_thickness_m * std::cos(geometry.hopper_angle_to_horizontal_rad());
      z_inner = std::clamp(z_inner, 0.0, geometry.top_z_m());
      const double r_inner = geometry.inner_radius_at(z_inner);
      dealii::Tensor<1, 3> e_h({-x[1], x[0], 0.0});
      e_h /= e_h.norm();
      const dealii::Tensor<1, 3> e_m = dealii::cross_product_3d(n, e_h);  // up the wall
      // The internal pressure and the solid push the wall outwards; the solid drags it down the
      // meridian.
      dealii::Tensor<1, 3> traction = pressure * n;
      if (solid) {
        const loads::WallPressures p = loads::wall_pressures_at(geometry, *solid, options, z_inner);
        traction += p.normal_Pa * n - p.friction_Pa * e_m;
      }
      return (r_inner / r_mid) * traction;
    };
  }
  shell_->assemble_system(loads);
  shell_->solve();
  solved_ = true;
}

double SiloShellModel::linear_buckling_factor() {
  if (!solved_) throw std::logic_error("linear_buckling_factor: solve a load case first");
  const std::vector<double> factors = shell_->buckling_load_factors(shell_->constraints(), 1);
  if (factors.empty()) throw std::runtime_error("linear buckling: no positive load factor converged");
  return factors.front();
}

WallPointResult wall_frame_result(const ShellPointResult& r) {
  WallPointResult w;
  const dealii::Tensor<1, 3> n = r.normal;
  dealii::Tensor<1, 3> e_h({-r.position[1], r.position[0], 0.0});
  e_h /= e_h.norm();
  const dealii::Tensor<1, 3> e_m = dealii::cross_product_3d(n, e_h);
  const double t = r.thickness_m;
  w.midsurface_point = r.position;
  w.radius_m = std::hypot(r.position[0], r.position[1]);
  w.N_meridional_N_m = e_m * (r.membrane_force * e_m);
  w.N_hoop_N_m = e_h * (r.membrane_force * e_h);
  w.N_shear_N_m = e_m * (r.membrane_force * e_h);
  w.M_meridional_N = e_m * (r.bending_moment * e_m);
  w.M_hoop_N = e_h * (r.bending_moment * e_h);
  w.M_twist_N = e_m * (r.bending_moment * e_h);
  // sigma(zeta) = N / t + 12 zeta M / t^3, inner face zeta = -t/2.
  const double b = 6.0 / (t * t);
  w.sigma_meridional_inner_Pa = w.N_meridional_N_m / t - b * w.M_meridional_N;
  w.sigma_meridional_outer_Pa = w.N_meridional_N_m / t + b * w.M_meridional_N;
  w.sigma_hoop_inner_Pa = w.N_hoop_N_m / t - b * w.M_hoop_N;
  w.sigma_hoop_outer_Pa = w.N_hoop_N_m / t + b * w.M_hoop_N;
  w.sigma_hoop_mid_Pa = w.N_hoop_N_m / t;
  const double shear_inner = w.N_shear_N_m / t - b * w.M_twist_N;
  const double shear_outer = w.N_shear_N_m / t + b * w.M_twist_N;
  w.sigma_vm_inner_Pa = von_mises(w.sigma_meridional_inner_Pa, w.sigma_hoop_inner_Pa, shear_inner);
  w.sigma_vm_outer_Pa = von_mises(w.sigma_meridional_outer_Pa, w.sigma_hoop_outer_Pa, shear_outer);
  w.sigma_max_principal_Pa =
      std::max(max_principal(w.sigma_meridional_inner_Pa, w.sigma_hoop_inner_Pa, shear_inner),
               max_principal(w.sigma_meridional_outer_Pa, w.sigma_hoop_outer_Pa, shear_outer));
  w.displacement_m = r.displacement;
  w.u_normal_m = r.displacement * n;
  w.deflection_m = r.displacement.norm();
  return w;
}

std::vector<WallPointResult> SiloShellModel::wall_results_on_cell(
    const dealii::DoFHandler<2, 3>::active_cell_iterator& cell, const dealii::Quadrature<2>& points) const {
  std::vector<WallPointResult> results;
  results.reserve(points.size());
  for (const ShellPointResult& r : shell_->results_on_cell(cell, points)) {
    results.push_back(wall_frame_result(r));
    results.back().location = locate_on_wall(settings_.geometry, cell, r.position);
  }
  return results;
}

WallPointResult SiloShellModel::wall_result(const dealii::DoFHandler<2, 3>::active_cell_iterator& cell,
                                            const dealii::Point<2>& unit_point) const {
  return wall_results_on_cell(cell, dealii::Quadrature<2>(unit_point)).front();
}

SiloShellSummary SiloShellModel::summary() const { return summary({}); }

SiloShellSummary SiloShellModel::summary(
    const std::function<bool(const geometry::WallLocation&)>& where) const {
  if (!solved_) throw std::logic_error("summary: solve a load case first");
  SiloShellSummary s;
  const dealii::QGaussLobatto<2> points(settings_.shell.degree + 1);
  bool first = true;
  for (const auto& cell : shell_->dof_handler().active_cell_iterators()) {
    for (const WallPointResult& w : wall_results_on_cell(cell, points)) {
      if (where && !where(w.location)) continue;
      ++s.points_rated;
      const double vm = std::max(w.sigma_vm_inner_Pa, w.sigma_vm_outer_Pa);
      if (first || vm > s.max_von_mises_Pa.value) s.max_von_mises_Pa = {vm, w.location};
      if (first || w.sigma_max_principal_Pa > s.max_principal_Pa.value)
        s.max_principal_Pa = {w.sigma_max_principal_Pa, w.location};
      if (first || w.deflection_m > s.max_deflection_m.value)
        s.max_deflection_m = {w.deflection_m, w.location};
      first = false;
    }
  }
  s.total_applied_force_N = shell_->force_balance().applied_force_N;
  s.support_reaction_N = shell_->force_balance().support_reaction_N;
  s.relative_residual = shell_->relative_residual();
  s.n_dofs = shell_->dof_handler().n_dofs();
  s.n_cells = triangulation_->n_active_cells();
  s.mpi_ranks = dealii::Utilities::MPI::n_mpi_processes(communicator_);
  s.hopper_class = hopper_class_;
  return s;
}

std::vector<WallPointResult> SiloShellModel::meridian(unsigned int per_cell) const {
  if (!solved_) throw std::logic_error("meridian: solve a load case first");
  if (per_cell < 2) throw std::invalid_argument("meridian: at least 2 points per cell");
  // The cells of the meridian theta = 0 are those whose vertex 0, at their lowest theta, lies on it.
  std::vector<std::pair<double, dealii::DoFHandler<2, 3>::active_cell_iterator>> cells;
  for (const auto& cell : shell_->dof_handler().active_cell_iterators()) {
    const dealii::Point<3> v = cell->vertex(0);
    if (std::abs(v[1]) < 1e-12 * (1.0 + std::abs(v[0])) && v[0] > 0.0) cells.emplace_back(v[2], cell);
  }
  std::sort(cells.begin(), cells.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<dealii::Point<2>> along;
  for (unsigned int k = 0; k < per_cell; ++k)
    along.emplace_back(0.0, static_cast<double>(k) / (per_cell - 1));
  const dealii::Quadrature<2> points(along);
  std::vector<WallPointResult> rows;
  for (const auto& [z, cell] : cells) {
    const std::vector<WallPointResult> on_cell = wall_results_on_cell(cell, points);
    rows.insert(rows.end(), on_cell.begin(), on_cell.end());
  }
  return rows;
}

std::string SiloShellModel::write_vtu(const std::string& directory, const std::string& stem,
                                      const std::vector<ExtraField>& extra) const {
  if (!solved_) throw std::logic_error("write_vtu: solve a load case first");
  const unsigned int degree = settings_.shell.degree;
  // The stress fields as discontinuous Q_p fields, evaluated at their support points.
  const dealii::FE_DGQ<2, 3> dg(degree);
  dealii::DoFHandler<2, 3> dg_handler(*triangulation_);
  dg_handler.distribute_dofs(dg);
  const std::vector<std::string> names{"u_normal_m",
                                       "N_meridional_N_m",
                                       "N_hoop_N_m",
                                       "M_meridional_N",
                                       "M_hoop_N",
                                       "sigma_vm_inner_Pa",
                                       "sigma_vm_outer_Pa",
                                       "sigma_max_principal_Pa",
                                       "sigma_meridional_inner_Pa",
                                       "sigma_meridional_outer_Pa",
                                       "sigma_hoop_inner_Pa",
                                       "sigma_hoop_outer_Pa"};
  std::vector<dealii::Vector<double>> fields(names.size(), dealii::Vector<double>(dg_handler.n_dofs()));
  const dealii::Quadrature<2> support(dg.get_unit_support_points());
  std::vector<dealii::types::global_dof_index> dofs(dg.n_dofs_per_cell());
  for (const auto& dg_cell : dg_handler.active_cell_iterators()) {
    const dealii::DoFHandler<2, 3>::active_cell_iterator cell(triangulation_.get(), dg_cell->level(),
                                                              dg_cell->index(), &shell_->dof_handler());
    dg_cell->get_dof_indices(dofs);
    const std::vector<WallPointResult> on_cell = wall_results_on_cell(cell, support);
    for (unsigned int i = 0; i < support.size(); ++i) {
      const WallPointResult& w = on_cell[i];
      const double values[] = {w.u_normal_m,
                               w.N_meridional_N_m,
                               w.N_hoop_N_m,
                               w.M_meridional_N,
                               w.M_hoop_N,
                               w.sigma_vm_inner_Pa,
                               w.sigma_vm_outer_Pa,
                               w.sigma_max_principal_Pa,
                               w.sigma_meridional_inner_Pa,
                               w.sigma_meridional_outer_Pa,
                               w.sigma_hoop_inner_Pa,
                               w.sigma_hoop_outer_Pa};
      for (std::size_t f = 0; f < names.size(); ++f) fields[f][dofs[i]] = values[f];
    }
  }
  // Building the patches is collective on a parallel triangulation (deal.II sets up ghosted vectors):
  // every rank takes part, rank 0 with every cell (it holds the whole solution), the others with none.
  const bool root = dealii::Utilities::MPI::this_mpi_process(communicator_) == 0;
  dealii::DataOut<2, 3> data_out;
  data_out.set_cell_selection(
      [root](const dealii::Triangulation<2, 3>& tria) {
        return root ? dealii::Triangulation<2, 3>::cell_iterator(tria.begin_active())
                    : dealii::Triangulation<2, 3>::cell_iterator(tria.end());
      },
      [](const dealii::Triangulation<2, 3>& tria, const dealii::Triangulation<2, 3>::cell_iterator& cell) {
        dealii::Triangulation<2, 3>::active_cell_iterator next(cell);
        ++next;
        return next == tria.end() ? dealii::Triangulation<2, 3>::cell_iterator(tria.end())
                                  : dealii::Triangulation<2, 3>::cell_iterator(next);
      });
  std::vector<std::string> solution_names{"displacement_m", "displacement_m", "displacement_m",
                                          "rotation_rad",   "rotation_rad",   "rotation_rad"};
  std::vector<dealii::DataComponentInterpretation::DataComponentInterpretation> interpretation(
      6, dealii::DataComponentInterpretation::component_is_part_of_vector);
  data_out.add_data_vector(shell_->dof_handler(), shell_->solution(), solution_names, interpretation);
  for (std::size_t f = 0; f < names.size(); ++f) data_out.add_data_vector(dg_handler, fields[f], names[f]);
  for (const ExtraField& field : extra) {
    if (&field.dof_handler->get_triangulation() != triangulation_.get())
      throw std::invalid_argument("write_vtu: the field " + field.name + " is not on this model's mesh");
    const unsigned int components = field.dof_handler->get_fe().n_components();
    if (components == 1) {
      data_out.add_data_vector(*field.dof_handler, *field.values, field.name);
    } else if (components == 3) {
      data_out.add_data_vector(*field.dof_handler, *field.values, std::vector<std::string>(3, field.name),
                               std::vector<dealii::DataComponentInterpretation::DataComponentInterpretation>(
                                   3, dealii::DataComponentInterpretation::component_is_part_of_vector));
    } else {
      throw std::invalid_argument("write_vtu: the field " + field.name +
                                  " is neither a scalar nor a 3-vector");
    }
  }
  dealii::Vector<double> region(triangulation_->n_active_cells());
  for (const auto& cell : triangulation_->active_cell_iterators())
    region[cell->active_cell_index()] = static_cast<double>(cell->material_id());
  data_out.add_data_vector(region, "region", dealii::DataOut<2, 3>::type_cell_data);
  data_out.build_patches(shell_->mapping(), degree, dealii::DataOut<2, 3>::curved_inner_cells);
  if (!root) return "";
  dealii::DataOutBase::VtkFlags flags;
  flags.write_higher_order_cells = true;
  data_out.set_flags(flags);
  const std::string file = directory + "/" + stem + ".vtu";
  std::ofstream out(file);
  if (!out) throw std::runtime_error("cannot write " + file);
  data_out.write_vtu(out);
  if (!out) throw std::runtime_error("error writing " + file);
  return file;
}

}  // namespace silo::fem
