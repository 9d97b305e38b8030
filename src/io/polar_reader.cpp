// XFOIL / XFLR5 / plain-column polar reader.
#include "flapir/io/polar_reader.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include "flapir/io/atomic_file.hpp"
#include "flapir/io/input_error.hpp"

namespace flapir::io {

namespace {

// Largest magnitude of a section coefficient accepted (a flat plate normal to the flow has
// c_d about 2).
constexpr double kMaxCoefficient = 10.0;

std::vector<std::string> split(const std::string& line) {
  std::string s = line;
  std::replace(s.begin(), s.end(), ',', ' ');
  std::replace(s.begin(), s.end(), '\t', ' ');
  std::istringstream is(s);
  std::vector<std::string> out;
  for (std::string tok; is >> tok;) out.push_back(tok);
  return out;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool parse_number(const std::string& tok, double& value) {
  char* end = nullptr;
  value = std::strtod(tok.c_str(), &end);
  return end != tok.c_str() && *end == '\0';
}

struct Columns {
  int alpha = 0, cl = 1, cd = 2, cm = 3;
};

// Finds the named columns in a header line; returns false when it is not a header.
bool header_columns(const std::vector<std::string>& toks, Columns& cols) {
  int alpha = -1, cl = -1, cd = -1, cm = -1;
  for (int i = 0; i < static_cast<int>(toks.size()); ++i) {
    const std::string t = lower(toks[i]);
    if ((t == "alpha" || t == "alpha_deg" || t == "aoa") && alpha < 0) alpha = i;
    else if (t == "cl" && cl < 0) cl = i;
    else if (t == "cd" && cd < 0) cd = i;
    else if (t == "cm" && cm < 0) cm = i;
  }
  if (alpha < 0 || cl < 0) return false;
  cols = {alpha, cl, cd, cm};
  return true;
}

}  // namespace

std::shared_ptr<const AirfoilPolar> read_polar(const std::string& path) {
  std::istringstream in(read_input_file(path, "polar file", kMaxTableFileBytes));
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  // An XFOIL/XFLR5 header anywhere: data starts after it (and after a dashed line).
  Columns cols;
  std::size_t first = 0;
  bool has_header = false;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    std::string l = lines[i];
    const auto hash = l.find('#');
    if (hash != std::string::npos) l = l.substr(0, hash);
    if (header_columns(split(l), cols)) {
      has_header = true;
      first = i + 1;
      if (first < lines.size() && lines[first].find("---") != std::string::npos) ++first;
      break;
    }
  }
  std::vector<PolarRow> rows;
  for (std::size_t i = first; i < lines.size(); ++i) {
    std::string l = lines[i];
    const auto hash = l.find('#');
    if (hash != std::string::npos) l = l.substr(0, hash);
    const std::vector<std::string> toks = split(l);
    if (toks.empty()) continue;
    const int line_no = static_cast<int>(i) + 1;
    std::vector<double> v(toks.size());
    for (std::size_t k = 0; k < toks.size(); ++k) {
      if (!parse_number(toks[k], v[k])) {
        if (!has_header && rows.empty()) {
          throw InputError(path, line_no, "",
                           "expected a header naming alpha and CL, or numeric rows "
                           "'alpha_deg cl [cd [cm]]'; got '" + toks[k] + "'");
        }
        throw InputError(path, line_no, "", "expected a number, got '" + toks[k] + "'");
      }
      if (!std::isfinite(v[k]))
        throw InputError(path, line_no, "", "value '" + toks[k] + "' is not finite");
    }
    const int need = std::max(cols.alpha, cols.cl) + 1;
    if (static_cast<int>(v.size()) < need)
      throw InputError(path, line_no, "", "expected at least " + std::to_string(need) +
                                              " columns, got " + std::to_string(v.size()));
    // Without a header the columns can only be the plain ones: an XFOIL polar whose header
    // was cut has CDp in the fourth column, which would be read as CM.
    if (!has_header && (v.size() < 2 || v.size() > 4))
      throw InputError(path, line_no, "",
                       "a polar without a header line must have the plain columns 'alpha_deg cl "
                       "[cd [cm]]'; this row has " + std::to_string(v.size()) +
                           " (an XFOIL or XFLR5 polar needs its header line 'alpha CL CD ...')");
    auto get = [&](int c) { return (c >= 0 && c < static_cast<int>(v.size())) ? v[c] : 0.0; };
    const PolarRow row{v[cols.alpha], v[cols.cl], get(cols.cd), get(cols.cm)};
    const auto out_of_range = [&](const char* what, double value, const char* range) {
      std::ostringstream os;
      os << value << " is outside the physical range " << range;
      throw InputError(path, line_no, what, os.str());
    };
    if (std::abs(row.alpha_deg) > 180.0) out_of_range("alpha", row.alpha_deg, "[-180, 180] deg");
    if (std::abs(row.cl) > kMaxCoefficient) out_of_range("cl", row.cl, "[-10, 10]");
    if (row.cd < -0.1 || row.cd > kMaxCoefficient) out_of_range("cd", row.cd, "[-0.1, 10]");
    if (std::abs(row.cm) > kMaxCoefficient) out_of_range("cm", row.cm, "[-10, 10]");
    rows.push_back(row);
  }
  try {
    return std::make_shared<const AirfoilPolar>(path, std::move(rows));
  } catch (const std::invalid_argument& e) {
    throw InputError(path, 0, "", std::string(e.what()).substr(path.size() + 2));
  }
}

PolarHeader read_polar_header(const std::string& path) {
  std::istringstream in(read_input_file(path, "polar file", kMaxTableFileBytes));
  PolarHeader h;
  Columns cols;
  for (std::string line; std::getline(in, line);) {
    if (header_columns(split(line), cols)) break;  // the data begin
    const std::string tag = "Calculated polar for:";
    if (const auto at = line.find(tag); at != std::string::npos) {
      std::string name = line.substr(at + tag.size());
      const auto b = name.find_first_not_of(" \t\r"), e = name.find_last_not_of(" \t\r");
      h.airfoil = b == std::string::npos ? "" : name.substr(b, e - b + 1);
    }
    // "Re =     0.060 e 6": a mantissa, then optionally "e <exponent>".
    if (const auto at = line.find("Re ="); at != std::string::npos) {
      std::istringstream is(line.substr(at + 4));
      double mantissa = 0.0;
      std::string e_tag;
      int exponent = 0;
      if (is >> mantissa) {
        h.reynolds = mantissa;
        if (is >> e_tag && lower(e_tag) == "e" && is >> exponent) h.reynolds *= std::pow(10.0, exponent);
      }
    }
  }
  return h;
}

}  // namespace flapir::io
