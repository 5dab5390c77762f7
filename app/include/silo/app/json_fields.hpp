// Reading the fields of a summary.json tolerantly: a missing field or one of another type reads as
// NaN, "", false or 0, without json::value's null-pointer paths that GCC's -Wnull-dereference flags.
#pragma once

#include <nlohmann/json.hpp>

#include <cmath>
#include <string>

namespace silo::app::json_fields {

inline double num(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : std::nan("");
}
inline std::string str(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_string() ? it->get<std::string>() : std::string();
}
inline bool flag(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_boolean() && it->get<bool>();
}
inline long count(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<long>() : 0;
}

}  // namespace silo::app::json_fields
