// The shell model of a case and its result files, shared by `silo fem` and the wall check.
#pragma once

#include "silo/app/parameters.hpp"
#include "silo/fem/silo_loads.hpp"
#include "silo/fem/silo_shell_model.hpp"
#include "silo/geometry/silo_geometry.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace silo::app {

/// The shell model of the case: its geometry, wall material and the Shell model subsection.
fem::SiloShellSettings shell_settings(const CaseParameters& params);

/// The EN 1991-4 style load case of `solid` (filling or discharge), with the deck's discharge and
/// bottom-load factors; the shallow-hopper rule is allowed (the summary names the class).
fem::SiloLoadCase en1991_load_case(const CaseParameters& params, const fem::loads::BulkSolid& solid,
                                   fem::loads::LoadCase load_case, const std::string& name);

/// A load case's name as a file stem: every character but letters, digits, '-' and '_' becomes '_'
/// (the wall check's files and the report's links to them).
std::string file_stem(const std::string& name);

/// [x, y, z].
nlohmann::json vector_json(const dealii::Tensor<1, 3>& v);

/// {"region": "barrel"|"hopper", "z_m", "theta_deg"}.
nlohmann::json location_json(const geometry::WallLocation& at);

/// The meridian theta = 0 as CSV (written atomically): z and r of the midsurface point, N, M,
/// the face stresses and the normal deflection, the inner-wall height.
void write_meridian_csv(const std::filesystem::path& file, const std::vector<fem::WallPointResult>& meridian,
                        const std::string& load_case);

/// A ParaView collection (written atomically) of (label, file) datasets, one time step each in order.
void write_pvd(const std::filesystem::path& file,
               const std::vector<std::pair<std::string, std::string>>& datasets);

}  // namespace silo::app
