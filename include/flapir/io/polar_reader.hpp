// Reading airfoil polars: XFOIL / XFLR5 polar files and plain column files.
#pragma once

#include <limits>
#include <memory>
#include <string>

#include "flapir/physics/airfoil_polar.hpp"

namespace flapir::io {

// Reads the polar at `path`.
// - XFOIL/XFLR5 files: the text before the column header (a line naming `alpha` and `CL`,
//   followed by a dashed line in XFOIL) is skipped; columns alpha, CL, CD, CM are located by
//   name (case-insensitive), other columns are ignored.
// - Plain files: `#` comments, an optional header line naming the columns as above, then
//   rows `alpha_deg cl [cd [cm]]` separated by spaces, tabs or commas; missing cd, cm are 0.
// Angles are in degrees; c_m about the quarter chord. Rows may be unsorted and repeated
// (see AirfoilPolar). Throws InputError naming the file and line for a missing file, a
// non-numeric value, a short row, or fewer than 2 distinct angles.
std::shared_ptr<const AirfoilPolar> read_polar(const std::string& path);

// What an XFOIL or XFLR5 polar's header says: the airfoil's name (the "Calculated polar for:"
// line, trimmed) and the Reynolds number (the "Re = 0.060 e 6" field); empty and NaN when the
// file does not say (plain columns). Throws InputError as read_polar for an unreadable file.
struct PolarHeader {
  std::string airfoil;
  double reynolds = std::numeric_limits<double>::quiet_NaN();
};
PolarHeader read_polar_header(const std::string& path);

}  // namespace flapir::io
