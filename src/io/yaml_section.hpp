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
  }

  std::string key(const std::string& k) const { return path_.empty() ? k : path_ + "." + k; }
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

  std::string text(const std::string& k, const std::string& fallback) const {
    if (!has(k)) return fallback;
    const YAML::Node n = entry(k);
    if (!n.IsScalar()) throw InputError(file_, line_of(n), key(k), "expected a text value");
    return n.as<std::string>();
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

inline std::string resolve(const std::string& base_dir, const std::string& name) {
  const std::filesystem::path p(name);
  return p.is_absolute() ? name : (std::filesystem::path(base_dir) / p).lexically_normal().string();
}

// The YAML document of the file at `path` (`what` names it in messages, e.g. "run file"):
// InputError for a missing file, a syntax error (with its line) or an empty document.
inline YAML::Node load_yaml_file(const std::string& path, const std::string& what) {
  if (!std::filesystem::exists(path)) throw InputError(path, 0, "", what + " not found");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::ParserException& e) {
    throw InputError(path, e.mark.line + 1, "", "YAML syntax error: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw InputError(path, 0, "", std::string("cannot read: ") + e.what());
  }
  if (!root || root.IsNull()) throw InputError(path, 0, "", "the " + what + " is empty");
  return root;
}

}  // namespace flapir::io::detail
