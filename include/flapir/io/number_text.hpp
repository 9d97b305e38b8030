// The one way FlapIR writes a number into a data file (CSV logs,
// histories, status): exact, so that the file reads back to the same double. (Text for people,
// the report's tables, uses 6 significant digits; checkpoints use hexadecimal floats.)
#pragma once

#include <charconv>
#include <cmath>
#include <string>

namespace flapir::io::detail {

// Appends the shortest decimal that reads back to the same double ("nan" for NaN, "inf",
// "-inf") to `out`.
inline void append_number(std::string& out, double v) {
  if (std::isnan(v)) {
    out += "nan";
    return;
  }
  char buf[32];
  const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;
  out.append(buf, end);
}

// The same as a string.
inline std::string number_text(double v) {
  std::string out;
  append_number(out, v);
  return out;
}

}  // namespace flapir::io::detail
