#pragma once

namespace silo::app {
/// The project version (CMake's PROJECT_VERSION).
const char* version();
/// The git commit the binary was configured from ("unknown" outside a checkout).
const char* git_commit();
}  // namespace silo::app
