#pragma once

namespace silo::app {
/// Display name of the embedded default deck (used in error messages and the manifest).
const char* embedded_default_case_name();
/// The text of cases/reference/soy12_d40_reduced.prm, compiled into the binary.
const char* embedded_default_case_text();
}  // namespace silo::app
