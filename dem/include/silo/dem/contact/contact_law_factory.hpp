// The one place that turns the chosen contact model into code. The force loops are templates on
// the law types, so the choice costs one switch per step and no virtual call per contact.
#pragma once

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

/// Calls `f.template operator()<Normal, Rolling>()` with the law types for the chosen models.
template <typename Functor>
decltype(auto) dispatch_contact_law(NormalTangentialLaw normal, RollingResistanceModel rolling, Functor&& f) {
  switch (normal) {
    case NormalTangentialLaw::hertz_mindlin:
      switch (rolling) {
        case RollingResistanceModel::none:
          return f.template operator()<HertzMindlin, RollingNone>();
        case RollingResistanceModel::constant_torque:
          return f.template operator()<HertzMindlin, RollingConstantTorque>();
        case RollingResistanceModel::epsd:
          return f.template operator()<HertzMindlin, RollingEPSD>();
      }
  }
  throw std::logic_error("dispatch_contact_law: unknown model");
}

}  // namespace silo::dem
