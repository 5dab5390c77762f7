#include "silo/coupling/wall_load_transfer.hpp"

#include "silo/fem/shell_mesh.hpp"
#include "silo/geometry/silo_geometry.hpp"

#include <deal.II/base/quadrature.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_tools.h>

#include <Eigen/Core>

#include <cmath>
#include <limits>
#include <map>
#include <sstream>

namespace silo::coupling {

namespace {

/// The midsurface point on the fibre through an inner-wall point, kept on the meshed midsurface:
/// the hopper's midsurface is cut by the orifice plane z = 0, so the fibre of an inner point within
/// (t_h / 2) cos(a) of the orifice ring would leave the mesh; its foot is then the ring (the lever
/// carries the difference, so the transfer stays exact).
dealii::Point<3> fibre_foot(const geometry::SiloGeometry& geometry, const dealii::Point<3>& inner) {
  const geometry::WallLocation at =
      geometry::locate_on_wall(geometry, Eigen::Vector3d(inner[0], inner[1], inner[2]));
  dealii::Point<3> x = fem::midsurface_point(geometry, at);
  if (x[2] < 0.0) {
    const fem::ShellMidsurface m = fem::shell_midsurface(geometry);
    const double r = m.hopper_radius_at(0.0);
    const double theta = at.theta_deg * M_PI / 180.0;
    x = dealii::Point<3>(r * std::cos(theta), r * std::sin(theta), 0.0);
  }
  return x;
}

std::string describe(const dealii::Point<3>& p) {
  std::ostringstream s;
  s.precision(4);
  s << "(" << p[0] << ", " << p[1] << ", " << p[2] << ") m";
  return s.str();
}

}  // namespace

WallLoadTransfer::WallLoadTransfer(const fem::SiloShellModel& model, const std::vector<WallElement>& elements,
                                   double tolerance_m) {
  const fem::ReissnerMindlinShell& shell = model.shell();
  const dealii::DoFHandler<2, 3>& dof_handler = shell.dof_handler();
  const dealii::MappingQ<2, 3>& mapping = shell.mapping();
  const dealii::FESystem<2, 3>& fe = shell.fe();
  const geometry::SiloGeometry& geometry = model.settings().geometry;
  dofs_per_cell_ = fe.n_dofs_per_cell();
  n_dofs_ = static_cast<unsigned int>(dof_handler.n_dofs());
  n_cells_ = model.triangulation().n_active_cells();
  cell_of_element_.assign(elements.size(), -1);
  centroids_.resize(elements.size());

  // Every DoF's support point and component (shared triangulation: every rank holds every cell).
  support_points_ = shell.dof_support_points();
  dof_component_.resize(n_dofs_);
  {
    std::vector<dealii::types::global_dof_index> dofs(dofs_per_cell_);
    for (const auto& cell : dof_handler.active_cell_iterators()) {
      cell->get_dof_indices(dofs);
      for (unsigned int i = 0; i < dofs_per_cell_; ++i)
        dof_component_[dofs[i]] = fe.system_to_component_index(i).first;
    }
  }
  components_.resize(dofs_per_cell_);
  for (unsigned int i = 0; i < dofs_per_cell_; ++i) components_[i] = fe.system_to_component_index(i).first;

  // Each element's cell and unit point, grouped by cell.
  std::map<unsigned int, std::vector<std::pair<std::uint32_t, dealii::Point<2>>>> by_cell;
  std::map<unsigned int, dealii::DoFHandler<2, 3>::active_cell_iterator> cell_iterator;
  for (std::size_t e = 0; e < elements.size(); ++e) {
    centroids_[e] = elements[e].centroid_m;
    if (elements[e].region != 0 && elements[e].region != 1) continue;
    const dealii::Point<3> foot = fibre_foot(geometry, elements[e].centroid_m);
    std::pair<dealii::DoFHandler<2, 3>::active_cell_iterator, dealii::Point<2>> found;
    bool located = false;
    try {
      found = dealii::GridTools::find_active_cell_around_point(mapping, dof_handler, foot);
      located = found.first.state() == dealii::IteratorState::valid;
    } catch (const std::exception&) {
      located = false;
    }
    if (!located) {
      // deal.II searches the cells around the nearest vertex only; near the crease or a rim of a
      // coarse mesh the point's cell can lie beyond them: search every cell for the one whose
      // projection of the point lies closest to it.
      double best = std::numeric_limits<double>::infinity();
      for (const auto& cell : dof_handler.active_cell_iterators()) {
        dealii::Point<2> unit;
        try {
          unit =
              dealii::GeometryInfo<2>::project_to_unit_cell(mapping.transform_real_to_unit_cell(cell, foot));
        } catch (const std::exception&) {
          continue;
        }
        const double distance = mapping.transform_unit_to_real_cell(cell, unit).distance(foot);
        if (distance < best) {
          best = distance;
          found = {cell, unit};
          located = true;
        }
      }
    }
    if (!located)
      throw GeometryMismatchError(
          "the DEM wall element " + std::to_string(e) + " at " + describe(elements[e].centroid_m) +
          " has no shell cell on its fibre: the shell mesh is not the DEM wall's silo");
    const unsigned int index = found.first->active_cell_index();
    by_cell[index].emplace_back(static_cast<std::uint32_t>(e),
                                dealii::GeometryInfo<2>::project_to_unit_cell(found.second));
    cell_iterator.emplace(index, found.first);
    cell_of_element_[e] = static_cast<int>(index);
  }

  for (const auto& [index, members] : by_cell) {
    const auto& cell = cell_iterator.at(index);
    std::vector<dealii::Point<2>> points;
    for (const auto& m : members) points.push_back(m.second);
    const dealii::Quadrature<2> quadrature(points);
    dealii::FEValues<2, 3> fv(
        mapping, fe, quadrature,
        dealii::update_values | dealii::update_quadrature_points | dealii::update_normal_vectors);
    fv.reinit(cell);
    const double half_thickness = 0.5 * shell.material_of(cell->material_id()).thickness_m;
    const std::size_t first_dof = cell_dofs_.size();
    cell_dofs_.resize(first_dof + dofs_per_cell_);
    std::vector<dealii::types::global_dof_index> dofs(dofs_per_cell_);
    cell->get_dof_indices(dofs);
    std::copy(dofs.begin(), dofs.end(), cell_dofs_.begin() + static_cast<std::ptrdiff_t>(first_dof));
    for (unsigned int q = 0; q < members.size(); ++q) {
      const std::uint32_t e = members[q].first;
      const dealii::Point<3> x = fv.quadrature_point(q);
      const dealii::Point<3> inner_face = x - half_thickness * fv.normal_vector(q);
      const double distance = elements[e].centroid_m.distance(inner_face);
      if (distance > largest_distance_m_) {
        largest_distance_m_ = distance;
        element_farthest_ = e;
      }
      if (distance > tolerance_m) {
        std::ostringstream s;
        s << "the DEM wall element " << e << " at " << describe(elements[e].centroid_m) << " lies "
          << distance * 1e3 << " mm from the shell's inner face (tolerance " << tolerance_m * 1e3
          << " mm): the shell mesh is not the DEM wall's silo (check the Geometry subsection of both runs)";
        throw GeometryMismatchError(s.str());
      }
      Entry entry;
      entry.element = e;
      entry.lever_m = elements[e].centroid_m - x;
      entry.first_dof = static_cast<std::uint32_t>(first_dof);
      entry.first_value = static_cast<std::uint32_t>(values_.size());
      for (unsigned int i = 0; i < dofs_per_cell_; ++i) values_.push_back(fv.shape_value(i, q));
      entries_.push_back(entry);
    }
  }
  n_transferred_ = entries_.size();
}

dealii::Vector<double> WallLoadTransfer::nodal_loads(
    const std::vector<dealii::Tensor<1, 3>>& element_force_N) const {
  if (element_force_N.size() != centroids_.size())
    throw std::invalid_argument("WallLoadTransfer::nodal_loads: one force per DEM wall element is needed");
  dealii::Vector<double> loads(n_dofs_);
  for (const Entry& entry : entries_) {
    const dealii::Tensor<1, 3>& f = element_force_N[entry.element];
    const dealii::Tensor<1, 3> m = dealii::cross_product_3d(entry.lever_m, f);
    const double* value = values_.data() + entry.first_value;
    const dealii::types::global_dof_index* dof = cell_dofs_.data() + entry.first_dof;
    for (unsigned int i = 0; i < dofs_per_cell_; ++i) {
      const unsigned int c = components_[i];
      loads[dof[i]] += value[i] * (c < 3 ? f[c] : m[c - 3]);
    }
  }
  return loads;
}

LoadResultant WallLoadTransfer::element_resultant(
    const std::vector<dealii::Tensor<1, 3>>& element_force_N) const {
  LoadResultant r;
  for (const Entry& entry : entries_) {
    const dealii::Tensor<1, 3>& f = element_force_N[entry.element];
    r.force_N += f;
    r.moment_N_m += dealii::cross_product_3d(centroids_[entry.element], f);
  }
  return r;
}

LoadResultant WallLoadTransfer::nodal_resultant(const dealii::Vector<double>& nodal_loads) const {
  LoadResultant r;
  for (unsigned int i = 0; i < nodal_loads.size() && i < n_dofs_; ++i) {
    const unsigned int c = dof_component_[i];
    if (c < 3) {
      dealii::Tensor<1, 3> f;
      f[c] = nodal_loads[i];
      r.force_N += f;
      r.moment_N_m += dealii::cross_product_3d(support_points_[i], f);
    } else {
      r.moment_N_m[c - 3] += nodal_loads[i];
    }
  }
  return r;
}

}  // namespace silo::coupling
