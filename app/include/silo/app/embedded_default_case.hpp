#pragma once

namespace silo::app {
/// Display name of the embedded default deck (used in error messages and the manifest).
const char* embedded_default_case_name();
/// The text of the deck that app/CMakeLists.txt names as SILO_DEFAULT_CASE
/// (cases/paper/soy12_d40_quick.prm), compiled into the binary.
const char* embedded_default_case_text();
/// The same condition with the study's whole 7 kg charge (cases/paper/soy12_d40.prm), for
/// `silo run --full`.
const char* embedded_full_case_name();
const char* embedded_full_case_text();
}  // namespace silo::app
