// Private to flapir_io: a YAML mapping with typed accessors whose errors name the file, the
// line and the key (InputError), shared by the design and run-file loaders.
#pragma once

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "flapir/io/atomic_file.hpp"
#include "flapir/io/input_error.hpp"

namespace flapir::io::detail {

inline std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

inline std::string nearest(const std::string& word, const std::vector<std::string>& options) {
  std::string best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const std::string& o : options) {
    const std::size_t d = edit_distance(word, o);
    if (d < best_d) {
      best_d = d;
      best = o;
    }
  }
  return best;
}

inline std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const std::string& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}

inline int line_of(const YAML::Node& n) { return n.Mark().line + 1; }

// Whether `s` is well-formed UTF-8 (no overlong forms, surrogates or code points past
// U+10FFFF) without ASCII control characters.
inline bool printable_utf8(const std::string& s) {
  for (std::size_t i = 0; i < s.size();) {
    const auto b = static_cast<unsigned char>(s[i]);
    if (b < 0x80) {
      if (b < 0x20 || b == 0x7f) return false;
      ++i;
      continue;
    }
    const int n = b >= 0xf0 ? 3 : b >= 0xe0 ? 2 : b >= 0xc2 ? 1 : -1;
    if (n < 0 || b > 0xf4 || i + static_cast<std::size_t>(n) >= s.size()) return false;
    unsigned code = b & (0x3fu >> n);
    for (int k = 1; k <= n; ++k) {
      const auto c = static_cast<unsigned char>(s[i + k]);
      if ((c & 0xc0) != 0x80) return false;
      code = (code << 6) | (c & 0x3fu);
    }
    if ((n == 2 && code < 0x800) || (n == 3 && (code < 0x10000 || code > 0x10ffff)) ||
        (code >= 0xd800 && code <= 0xdfff))
      return false;
    i += static_cast<std::size_t>(n) + 1;
  }
  return true;
}

// A YAML mapping at a key path, with typed accessors that raise InputError.
class Section {
 public:
  Section(YAML::Node node, std::string path, const std::string& file,
          std::map<std::string, int>& lines)
      : node_(std::move(node)), path_(std::move(path)), file_(file), lines_(lines) {
    if (!node_.IsMap())
      throw InputError(file_, line_of(node_), path_.empty() ? "(top level)" : path_,
                       "expected a mapping of keys to values");
    lines_[path_] = line_of(node_);
    refuse_duplicate_keys(node_, path_, file_);
  }

  // yaml-cpp keeps every duplicate key of a mapping and answers lookups with the first, so a
  // later edit of a repeated key would be ignored: refused, naming both lines.
  static void refuse_duplicate_keys(const YAML::Node& map, const std::string& path,
                                    const std::string& file) {
    std::map<std::string, int> seen;
    for (const auto& kv : map) {
      const std::string k = kv.first.Scalar();
      const auto [at, fresh] = seen.emplace(k, line_of(kv.first));
      if (!fresh)
        throw InputError(file, line_of(kv.first), path.empty() ? k : path + "." + k,
                         "duplicate key (first given on line " + std::to_string(at->second) +
                             "): remove one of them");
    }
  }

  std::string key(const std::string& k) const { return path_.empty() ? k : path_ + "." + k; }
  // The mapping's keys, in file order.
  std::vector<std::string> keys() const {
    std::vector<std::string> out;
    for (const auto& kv : node_) out.push_back(kv.first.Scalar());
    return out;
  }
  bool has(const std::string& k) const { return static_cast<bool>(node_[k]); }
  YAML::Node raw(const std::string& k) const { return node_[k]; }
  int line() const { return line_of(node_); }
  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }
  std::map<std::string, int>& lines() const { return lines_; }

  // Rejects keys outside `allowed`, suggesting the nearest valid one.
  void only(const std::vector<std::string>& allowed) const {
    for (const auto& kv : node_) {
      const std::string k = kv.first.as<std::string>();
      if (std::find(allowed.begin(), allowed.end(), k) == allowed.end())
        throw InputError(file_, line_of(kv.first), key(k),
                         "unknown key; did you mean '" + nearest(k, allowed) +
                             "'? (valid keys: " + join(allowed) + ")");
    }
  }

  void require(const std::string& k, const std::string& what) const {
    if (!has(k)) throw InputError(file_, line(), key(k), "required key missing: " + what);
  }

  double number(const std::string& k, double fallback) const {
    if (!has(k)) return fallback;
    const YAML::Node n = entry(k);
    if (!n.IsScalar()) throw InputError(file_, line_of(n), key(k), "expected a number");
    try {
      return n.as<double>();
    } catch (const YAML::Exception&) {
      throw InputError(file_, line_of(n), key(k),
                       "expected a number, got '" + n.as<std::string>() + "'");
    }
  }

  int integer(const std::string& k, int fallback) const {
    if (!has(k)) return fallback;
    const YAML::Node n = entry(k);
    if (n.IsScalar()) {
      try {
        const long long v = n.as<long long>();
        if (v >= std::numeric_limits<int>::min() && v <= std::numeric_limits<int>::max())
          return static_cast<int>(v);
        throw InputError(file_, line_of(n), key(k), "integer out of range: " + n.as<std::string>());
      } catch (const YAML::Exception&) {
      }
    }
    throw InputError(file_, line_of(n), key(k),
                     "expected an integer, got '" + (n.IsScalar() ? n.as<std::string>() : "a collection") + "'");
  }

  // A text value; refused unless it is valid UTF-8 without control characters (text ends up
  // in CSV headers, file names and messages).
  std::string text(const std::string& k, const std::string& fallback) const {
    if (!has(k)) return fallback;
    const YAML::Node n = entry(k);
    if (!n.IsScalar()) throw InputError(file_, line_of(n), key(k), "expected a text value");
    const std::string v = n.as<std::string>();
    if (!printable_utf8(v))
      throw InputError(file_, line_of(n), key(k),
                       "expected text in UTF-8 without control characters");
    return v;
  }

  bool boolean(const std::string& k, bool fallback) const {
    if (!has(k)) return fallback;
    const YAML::Node n = entry(k);
    if (n.IsScalar()) {
      try {
        return n.as<bool>();
      } catch (const YAML::Exception&) {
      }
    }
    throw InputError(file_, line_of(n), key(k), "expected true or false");
  }

  // The list at `k` (required to be a sequence; `what` describes its items).
  YAML::Node sequence(const std::string& k, const std::string& what) const {
    const YAML::Node n = entry(k);
    if (!n.IsSequence()) throw InputError(file_, line_of(n), key(k), "expected a list of " + what);
    return n;
  }

  template <typename Enum>
  Enum choice(const std::string& k, Enum fallback,
              const std::vector<std::pair<std::string, Enum>>& options) const {
    if (!has(k)) return fallback;
    const std::string v = text(k, "");
    std::vector<std::string> names;
    for (const auto& [name, value] : options) {
      if (name == v) return value;
      names.push_back(name);
    }
    throw InputError(file_, line_of(node_[k]), key(k),
                     "unknown value '" + v + "'; did you mean '" + nearest(v, names) +
                         "'? (one of: " + join(names) + ")");
  }

  Section child(const std::string& k) const { return Section(node_[k], key(k), file_, lines_); }

 private:
  // The value at `k`, its line recorded for later messages about the key.
  YAML::Node entry(const std::string& k) const {
    const YAML::Node n = node_[k];
    lines_[key(k)] = line_of(n);
    return n;
  }

  YAML::Node node_;
  std::string path_;
  const std::string& file_;
  std::map<std::string, int>& lines_;
};

// `name` (a file named in a file in `base_dir`) as an absolute path, so that every message
// about it says where it was looked for.
inline std::string resolve(const std::string& base_dir, const std::string& name) {
  const std::filesystem::path p(name);
  if (p.is_absolute()) return p.lexically_normal().string();
  return std::filesystem::absolute(std::filesystem::path(base_dir) / p).lexically_normal().string();
}

// The YAML document of the file at `path` (`what` names it in messages, e.g. "run file"):
// InputError for a missing, unreadable or oversized file (read_input_file), a syntax error
// (with its line) or an empty document.
// Parses `text`, read from `path` (a file, or a name for text from elsewhere), as one YAML
// document, the `what` of a message.
inline YAML::Node parse_yaml_text(const std::string& text, const std::string& path,
                                  const std::string& what) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(path, e.mark.line + 1, "", "YAML syntax error: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw InputError(path, 0, "", std::string("cannot read: ") + e.what());
  }
  if (!root || root.IsNull()) throw InputError(path, 0, "", "the " + what + " is empty");
  return root;
}

inline YAML::Node load_yaml_file(const std::string& path, const std::string& what) {
  return parse_yaml_text(read_input_file(path, what, kMaxYamlFileBytes), path, what);
}

}  // namespace flapir::io::detail
