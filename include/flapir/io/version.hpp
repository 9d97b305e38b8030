// FlapIR's version: the project version of CMakeLists.txt and the git commit the build came
// from (written into launch.yaml and printed by flapir --version).
#pragma once

#include <string>

namespace flapir::io {

// The project version, e.g. "0.1.0".
const char* project_version();
// The commit's abbreviated hash with "-modified" when the work tree had changes, or "unknown"
// outside a git checkout.
const char* source_commit();
// "0.1.0 (commit 1a2b3c4d5e6f)".
std::string version_text();

}  // namespace flapir::io
