#pragma once

namespace silo::app {
/// The project version (CMake's PROJECT_VERSION).
const char* version();
/// The git commit the binary was configured from ("unknown" outside a checkout).
const char* git_commit();
/// The DEM engine's identity (cmake/GitVersion.cmake): equal for two builds that run a deck to
/// bitwise the same files; runs are kept and resumed by it.
const char* dem_engine();
}  // namespace silo::app
