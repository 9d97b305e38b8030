// Checkpoint files (see checkpoint.hpp). Format, one item per line:
//   flapir-checkpoint 3
//   config <hash> | algorithm <run-file name, or - when not recorded> | max_generations <n> |
//   max_evaluations <n> | generation <n> | evaluations <n> | wall_time <hex float> |
//   sessions <n> | fitness_log_bytes <n> | evaluations_log_bytes <n> |
//   stop_reason <text or -> | hypervolume_reference <k> <v>...
//   population <n>, then n individual lines; archive <n>, then n individual lines
//   memory <H> <slot> <F memories>... <CR memories>... (H = 0 for classic DE; not in format 1)
//   refinement none | refinement <evaluations> <algorithm> <improved> <nlopt result>, then
//   the start and best as individual lines
//   checksum <FNV-1a of everything above>
// Formats 1 and 2 have no algorithm line.
// Individual line:
//   ind <F> <CR> x <n> <v>... obj <n> <v>... con <n> <v>... ok <0|1> failure <text or ->
// Numbers are hexadecimal floats without the 0x prefix (std::to_chars): exact round trip.
#include "flapir/run/checkpoint.hpp"

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "flapir/io/atomic_file.hpp"
#include "flapir/io/input_error.hpp"
#include "flapir/io/run_config.hpp"

namespace flapir::run {

using io::Durability;
using io::InputError;
using io::read_file;
using io::sync_path;
using io::write_file_atomically;

namespace fs = std::filesystem;

std::string hash_text(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char ch : text) {
    h ^= ch;
    h *= 0x100000001b3ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016" PRIx64, h);
  return buf;
}

namespace {

constexpr const char* kMagic = "flapir-checkpoint 3";
// Formats 1 (before jSO and L-SHADE: no memory line) and 2 (before L-SHADE-NLPSR: no
// algorithm line), still read.
constexpr const char* kMagicFormat1 = "flapir-checkpoint 1";
constexpr const char* kMagicFormat2 = "flapir-checkpoint 2";

// Appends the exact hexadecimal form of v without the 0x prefix, e.g. "-1.8e9a3p-1", "inf",
// "nan". (Appending to one string: an ostream cost three times as much per checkpoint.)
void put_hex(std::string& out, double v) {
  char buf[40];
  const auto end = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::hex).ptr;
  out.append(buf, end);
}

std::string one_line(const std::string& text) {
  std::string out = text.empty() ? "-" : text;
  for (char& ch : out)
    if (ch == '\n' || ch == '\r') ch = ' ';
  return out;
}

void put_vector(std::string& out, const char* tag, const std::vector<double>& v) {
  out += ' ';
  out += tag;
  out += ' ';
  out += std::to_string(v.size());
  for (double d : v) {
    out += ' ';
    put_hex(out, d);
  }
}

void put_individual(std::string& out, const opt::Individual& ind) {
  out += "ind ";
  put_hex(out, ind.f);
  out += ' ';
  put_hex(out, ind.cr);
  put_vector(out, "x", ind.x);
  put_vector(out, "obj", ind.evaluation.objectives);
  put_vector(out, "con", ind.evaluation.constraints);
  out += ind.evaluation.ok ? " ok 1 failure " : " ok 0 failure ";
  out += one_line(ind.evaluation.failure);
  out += '\n';
}

// Reads the lines of a checkpoint body, raising InputError with the line number.
class Reader {
 public:
  Reader(const std::string& body, const std::string& file) : in_(body), file_(file) {}

  std::istringstream line(const std::string& tag) {
    std::string text;
    ++line_;
    if (!std::getline(in_, text)) fail(tag, "unexpected end of the checkpoint");
    std::istringstream is(text);
    std::string word;
    if (!(is >> word) || word != tag) fail(tag, "expected '" + tag + "', found '" + text + "'");
    return is;
  }
  template <typename T>
  T value(const std::string& tag) {
    std::istringstream is = line(tag);
    T v{};
    if (!(is >> v)) fail(tag, "expected a value after '" + tag + "'");
    return v;
  }
  // A count >= `least` (what the run can have reached).
  template <typename T>
  T at_least(const std::string& tag, T least) {
    const T v = value<T>(tag);
    if (v < least) fail(tag, "must be >= " + std::to_string(least) + ", found " + std::to_string(v));
    return v;
  }
  std::string rest(std::istringstream& is) {
    std::string r;
    std::getline(is >> std::ws, r);
    return r == "-" ? "" : r;
  }
  double number(std::istringstream& is, const std::string& tag) {
    std::string word;
    if (!(is >> word)) fail(tag, "missing number");
    double v = 0.0;
    const char* last = word.data() + word.size();
    const auto [end, error] = std::from_chars(word.data(), last, v, std::chars_format::hex);
    if (error != std::errc() || end != last) fail(tag, "not a number: '" + word + "'");
    // libstdc++ parses "nan" with payload 1; restore the default quiet NaN that was written.
    if (std::isnan(v)) v = std::copysign(std::numeric_limits<double>::quiet_NaN(), word[0] == '-' ? -1.0 : 1.0);
    return v;
  }
  std::vector<double> vector(std::istringstream& is, const std::string& tag) {
    std::string word;
    std::size_t n = 0;
    if (!(is >> word) || word != tag || !(is >> n) || n > 100000) fail(tag, "malformed list");
    std::vector<double> v(n);
    for (double& d : v) d = number(is, tag);
    return v;
  }
  opt::Individual individual() {
    std::istringstream is = line("ind");
    opt::Individual ind;
    ind.f = number(is, "ind");
    ind.cr = number(is, "ind");
    if (!(ind.f >= 0.0 && ind.f <= 2.0 && ind.cr >= 0.0 && ind.cr <= 1.0))
      fail("ind", "F must lie in [0, 2] and CR in [0, 1]");
    ind.x = vector(is, "x");
    for (double v : ind.x)
      if (!std::isfinite(v)) fail("ind", "a design variable is not finite");
    ind.evaluation.objectives = vector(is, "obj");
    ind.evaluation.constraints = vector(is, "con");
    std::string word;
    int ok = 0;
    if (!(is >> word) || word != "ok" || !(is >> ok)) fail("ind", "missing ok flag");
    ind.evaluation.ok = ok != 0;
    if (!(is >> word) || word != "failure") fail("ind", "missing failure text");
    ind.evaluation.failure = rest(is);
    return ind;
  }
  std::vector<opt::Individual> individuals(const std::string& tag) {
    const auto n = value<std::size_t>(tag);
    if (n > 1000000) fail(tag, "implausible count");
    std::vector<opt::Individual> out;
    for (std::size_t i = 0; i < n; ++i) out.push_back(individual());
    return out;
  }
  [[noreturn]] void fail(const std::string& key, const std::string& message) const {
    throw InputError(file_, line_, key, message);
  }

 private:
  std::istringstream in_;
  const std::string& file_;
  int line_ = 1;  // the format line, read before the body
};

}  // namespace

std::string serialize_checkpoint(const Checkpoint& c) {
  std::string out;
  out.reserve(256 + 256 * (c.state.population.size() + c.state.archive.size()));
  const auto line = [&](const char* key, const std::string& value) {
    out += key;
    out += ' ';
    out += value;
    out += '\n';
  };
  out += kMagic;
  out += '\n';
  line("config", c.config_hash);
  line("algorithm", one_line(c.algorithm));
  line("max_generations", std::to_string(c.max_generations));
  line("max_evaluations", std::to_string(c.max_evaluations));
  line("generation", std::to_string(c.state.generation));
  line("evaluations", std::to_string(c.state.evaluations));
  out += "wall_time ";
  put_hex(out, c.wall_time_s);
  out += '\n';
  line("sessions", std::to_string(c.sessions));
  line("fitness_log_bytes", std::to_string(c.fitness_log_bytes));
  line("evaluations_log_bytes", std::to_string(c.evaluations_log_bytes));
  line("stop_reason", one_line(c.state.stop_reason));
  out += "hypervolume_reference " + std::to_string(c.hypervolume_reference.size());
  for (double v : c.hypervolume_reference) {
    out += ' ';
    put_hex(out, v);
  }
  out += '\n';
  line("population", std::to_string(c.state.population.size()));
  for (const opt::Individual& ind : c.state.population) put_individual(out, ind);
  line("archive", std::to_string(c.state.archive.size()));
  for (const opt::Individual& ind : c.state.archive) put_individual(out, ind);
  out += "memory " + std::to_string(c.state.memory_f.size()) + ' ' + std::to_string(c.state.memory_slot);
  for (const std::vector<double>* memory : {&c.state.memory_f, &c.state.memory_cr})
    for (double v : *memory) {
      out += ' ';
      put_hex(out, v);
    }
  out += '\n';
  if (!c.refinement) {
    out += "refinement none\n";
  } else {
    const opt::RefinementResult& r = *c.refinement;
    line("refinement", std::to_string(r.evaluations) + ' ' + r.algorithm + ' ' +
                           (r.improved ? "1" : "0") + ' ' + one_line(r.nlopt_result));
    put_individual(out, {r.start_x, r.start, 0.0, 0.0});
    put_individual(out, {r.x, r.best, 0.0, 0.0});
  }
  return out + "checksum " + hash_text(out) + "\n";
}

Checkpoint parse_checkpoint(const std::string& text, const std::string& file) {
  const std::size_t at = text.rfind("checksum ");
  if (at == std::string::npos || (at > 0 && text[at - 1] != '\n'))
    throw InputError(file, 0, "checksum",
                     "no checksum line: the checkpoint is truncated or not a FlapIR checkpoint");
  std::string stored = text.substr(at + 9);
  while (!stored.empty() && (stored.back() == '\n' || stored.back() == '\r')) stored.pop_back();
  const std::string body = text.substr(0, at);
  const int checksum_line = static_cast<int>(std::count(body.begin(), body.end(), '\n')) + 1;
  if (stored != hash_text(body))
    throw InputError(file, checksum_line, "checksum",
                     "checksum mismatch: the checkpoint is corrupt or was edited");
  const auto starts = [&](const char* magic) {
    return body.rfind(std::string(magic) + "\n", 0) == 0;
  };
  const bool format1 = starts(kMagicFormat1), format2 = starts(kMagicFormat2);
  if (!format1 && !format2 && !starts(kMagic))
    throw InputError(file, 1, "", "not a FlapIR checkpoint of format 1, 2 or 3");

  Reader r(body.substr(std::string(kMagic).size() + 1), file);
  Checkpoint c;
  c.config_hash = r.value<std::string>("config");
  if (!format1 && !format2) {
    c.algorithm = r.value<std::string>("algorithm");
    if (c.algorithm == "-")
      c.algorithm.clear();
    else if (!io::algorithm_of_name(c.algorithm))
      r.fail("algorithm", "unknown optimiser '" + c.algorithm + "'");
  }
  c.max_generations = r.at_least<int>("max_generations", 0);
  c.max_evaluations = r.at_least<long long>("max_evaluations", 0);
  c.state.generation = r.at_least<int>("generation", 0);
  c.state.evaluations = r.at_least<long long>("evaluations", 1);
  {
    std::istringstream is = r.line("wall_time");
    c.wall_time_s = r.number(is, "wall_time");
    if (!(std::isfinite(c.wall_time_s) && c.wall_time_s >= 0.0))
      r.fail("wall_time", "must be a finite number of seconds >= 0");
  }
  c.sessions = r.at_least<int>("sessions", 1);
  c.fitness_log_bytes = r.value<std::uint64_t>("fitness_log_bytes");
  c.evaluations_log_bytes = r.value<std::uint64_t>("evaluations_log_bytes");
  {
    std::istringstream is = r.line("stop_reason");
    c.state.stop_reason = r.rest(is);
  }
  {
    std::istringstream is = r.line("hypervolume_reference");
    std::size_t n = 0;
    if (!(is >> n) || n > 64) r.fail("hypervolume_reference", "malformed list");
    for (std::size_t k = 0; k < n; ++k) c.hypervolume_reference.push_back(r.number(is, "hypervolume_reference"));
  }
  c.state.population = r.individuals("population");
  c.state.archive = r.individuals("archive");
  if (!format1) {
    std::istringstream memory = r.line("memory");
    std::size_t h = 0;
    if (!(memory >> h >> c.state.memory_slot) || h > 1000) r.fail("memory", "malformed memory line");
    for (std::vector<double>* m : {&c.state.memory_f, &c.state.memory_cr})
      for (std::size_t k = 0; k < h; ++k) m->push_back(r.number(memory, "memory"));
  }
  std::istringstream is = r.line("refinement");
  std::string first;
  is >> first;
  if (first != "none") {
    opt::RefinementResult res;
    const auto [end, error] = std::from_chars(first.data(), first.data() + first.size(), res.evaluations);
    if (error != std::errc() || end != first.data() + first.size() || res.evaluations < 0)
      r.fail("refinement", "expected 'none' or a count of evaluations, found '" + first + "'");
    int improved = 0;
    if (!(is >> res.algorithm >> improved)) r.fail("refinement", "expected the algorithm and the improved flag");
    res.improved = improved != 0;
    res.nlopt_result = r.rest(is);
    const opt::Individual start = r.individual(), best = r.individual();
    res.start_x = start.x;
    res.start = start.evaluation;
    res.x = best.x;
    res.best = best.evaluation;
    c.refinement = res;
  }
  return c;
}

Checkpoint read_checkpoint(const std::string& path) {
  const std::optional<std::string> text = read_file(path);
  if (!text) throw InputError(path, 0, "", "checkpoint not found");
  return parse_checkpoint(*text, path);
}

namespace {

// Points `link` at `target` (a name in the same directory) atomically: a new symlink renamed
// over the old one.
void replace_symlink(const fs::path& link, const std::string& target) {
  const fs::path tmp = link.string() + ".tmp." + std::to_string(::getpid());
  std::error_code exists;
  fs::create_symlink(target, tmp, exists);
  if (exists) {  // left by a process of the same id that was killed here
    fs::remove(tmp);
    fs::create_symlink(target, tmp);
  }
  fs::rename(tmp, link);
}

std::string link_target(const fs::path& link) {
  std::error_code ec;
  const fs::path target = fs::read_symlink(link, ec);
  return ec ? std::string() : target.string();
}

}  // namespace

void write_checkpoint(const Checkpoint& c, const std::string& path, Durability durability) {
  // The contents go to a new file named by their hash; `path` and `path`.prev are symlinks
  // to the current and the previous file. Writing a new file and renaming a symlink avoids
  // replacing a file's data by rename, which ext4 answers with an immediate flush (0.1-0.4 ms
  // per generation, a quarter of the run loop's own time).
  const fs::path link(path);
  const fs::path dir = link.parent_path().empty() ? fs::path(".") : link.parent_path();
  const fs::path prev_link = path + ".prev";
  const std::string text = serialize_checkpoint(c);
  const std::string name = link.filename().string() + "." + hash_text(text);
  const std::string current = link_target(link), previous = link_target(prev_link);
  if (!fs::is_symlink(link) && fs::exists(link))
    throw std::runtime_error(path + " is not a checkpoint link written by FlapIR");
  if (name != current) {
    write_file_atomically((dir / name).string(), text, durability);
    if (!current.empty()) replace_symlink(prev_link, current);
    replace_symlink(link, name);
    if (!previous.empty() && previous != current && previous != name) fs::remove(dir / previous);
  }
  if (durability == Durability::kSynced) sync_path(dir.string());
}

}  // namespace flapir::run
