// The contact models a case can choose, by name. The force loops are templates on the law types;
// the one switch that picks them, once per step, is Simulation::compute_forces
// (dem/src/contact_forces.cpp), so there is no virtual call per contact. A new law is one header
// beside this one, one enum value here and one case in that switch.
#pragma once

#include "silo/dem/contact/capillary_bridge.hpp"
#include "silo/dem/contact/hertz_mindlin.hpp"
#include "silo/dem/contact/rolling_resistance.hpp"

#include <stdexcept>
#include <string>

namespace silo::dem {

enum class NormalTangentialLaw { hertz_mindlin };
enum class RollingResistanceModel { none, constant_torque /* type A */, epsd /* type C */ };

inline RollingResistanceModel rolling_model_from_string(const std::string& name) {
  if (name == "none") return RollingResistanceModel::none;
  if (name == "type A" || name == "A" || name == "constant torque") {
    return RollingResistanceModel::constant_torque;
  }
  if (name == "type C" || name == "C" || name == "epsd") return RollingResistanceModel::epsd;
  throw std::invalid_argument("unknown rolling resistance model '" + name + "'");
}

inline const char* to_string(RollingResistanceModel m) {
  switch (m) {
    case RollingResistanceModel::none:
      return "none";
    case RollingResistanceModel::constant_torque:
      return "type A (constant torque)";
    case RollingResistanceModel::epsd:
      return "type C (EPSD)";
  }
  return "?";
}

}  // namespace silo::dem
