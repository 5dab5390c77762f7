#include "silo/coupling/wall_assessment.hpp"

#include <algorithm>
#include <stdexcept>

namespace silo::coupling {

void rate(CaseAssessment& a, const AssessmentLimits& limits) {
  if (!(limits.allowable_stress_Pa > 0.0) || !(limits.deflection_limit_m > 0.0) ||
      !(limits.required_lba_factor > 0.0))
    throw std::invalid_argument(
        "the allowable stress, the deflection limit and the required LBA factor must be > 0");
  a.von_mises_ratio = a.shell.max_von_mises_Pa.value / limits.allowable_stress_Pa;
  a.tension_ratio = std::max(0.0, a.shell.max_principal_Pa.value) / limits.allowable_stress_Pa;
  a.deflection_ratio = a.shell.max_deflection_m.value / limits.deflection_limit_m;
  a.buckling_ratio.reset();
  if (a.shell.lba_factor) a.buckling_ratio = limits.required_lba_factor / *a.shell.lba_factor;
  a.utilization = a.von_mises_ratio;
  a.governing = "von Mises";
  a.governing_at = a.shell.max_von_mises_Pa.at;
  if (a.tension_ratio > a.utilization) {
    a.utilization = a.tension_ratio;
    a.governing = "tension";
    a.governing_at = a.shell.max_principal_Pa.at;
  }
  if (a.deflection_ratio > a.utilization) {
    a.utilization = a.deflection_ratio;
    a.governing = "deflection";
    a.governing_at = a.shell.max_deflection_m.at;
  }
  if (a.buckling_ratio && (*a.buckling_ratio > a.utilization || !(*a.shell.lba_factor > 0.0))) {
    // The buckling mode is global; its location is given as that of the largest compression's
    // companion, the largest von Mises stress.
    a.utilization = *a.buckling_ratio;
    a.governing = "buckling";
    a.governing_at = a.shell.max_von_mises_Pa.at;
  }
  a.safe = a.utilization <= 1.0;
}

ZoneRating rate_zone(const fem::SiloShellModel& model, const WallZone& zone, const AssessmentLimits& limits) {
  if (!(zone.s_max_m >= zone.s_min_m))
    throw std::invalid_argument("the wall zone " + zone.name + " has its upper end below its lower one");
  const geometry::SiloGeometry& geometry = model.settings().geometry;
  ZoneRating r;
  r.zone = zone;
  r.shell = model.summary([&](const geometry::WallLocation& at) {
    const double s = geometry::meridional_position_m(geometry, at.region, at.z_m);
    return s >= zone.s_min_m && s <= zone.s_max_m;
  });
  if (r.shell.points_rated == 0)
    throw std::invalid_argument("no point of the shell lies in the wall zone " + zone.name + " (s = " +
                                std::to_string(zone.s_min_m) + " to " + std::to_string(zone.s_max_m) + " m)");
  // The same ratios as rate() without the (global) buckling one.
  CaseAssessment a;
  a.shell = r.shell;
  rate(a, limits);
  r.von_mises_ratio = a.von_mises_ratio;
  r.tension_ratio = a.tension_ratio;
  r.deflection_ratio = a.deflection_ratio;
  r.utilization = a.utilization;
  r.governing = a.governing;
  r.governing_at = a.governing_at;
  r.safe = a.safe;
  return r;
}

CaseAssessment assess_load_case(fem::SiloShellModel& model, const fem::SiloLoadCase& load_case,
                                const dealii::Vector<double>* nodal_loads, const AssessmentLimits& limits,
                                const WallZone* zone) {
  CaseAssessment a;
  a.name = load_case.name;
  dealii::Vector<double>& loads = model.nodal_loads();
  if (nodal_loads) {
    if (nodal_loads->size() != loads.size())
      throw std::invalid_argument("assess_load_case: the nodal loads are not the model's size");
    loads = *nodal_loads;
  } else {
    loads = 0.0;
  }
  model.solve(load_case);
  a.shell = model.summary();
  if (zone) a.zone = rate_zone(model, *zone, limits);
  if (limits.buckling_analysis) a.shell.lba_factor = model.linear_buckling_factor();
  a.meridian = model.meridian(8);
  rate(a, limits);
  return a;
}

}  // namespace silo::coupling
