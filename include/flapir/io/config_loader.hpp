// Loading a design from YAML (the `flapir simulate` file; schema in configs/README.md).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "flapir/physics/design.hpp"

namespace flapir::io {

// A design read from a file, with notes worth showing the user (polar gaps, merged angles).
struct LoadedDesign {
  Design design;
  std::vector<std::string> notes;
  std::map<std::string, int> lines;  // the line of each key path read, for later messages
};

// Reads and validates the design file at `path`. Relative file names inside it (airfoil
// polars, motion tables) are resolved against the file's directory. Throws InputError naming
// the file, the line and the key for: a missing file, YAML syntax errors, a missing required
// key, an unknown key (with the nearest valid key suggested), a wrong type, or a non-physical
// value (negative chord, zero steps, NaN, sizes beyond the solver's limits).
LoadedDesign load_design(const std::string& path);

// The same for a design given as YAML (or JSON) text rather than a file (the Python module's
// designs from a dict): errors name `source_name` as their file, and relative file names are
// resolved against `base_dir` (empty: the working directory).
LoadedDesign load_design_text(const std::string& text, const std::string& source_name,
                              const std::string& base_dir);

// Writes `design` as a complete YAML design file that load_design() reads back to the same
// design (motion tables inline, airfoil by its file path). Atomic.
void write_design(const Design& design, const std::string& path);

}  // namespace flapir::io
