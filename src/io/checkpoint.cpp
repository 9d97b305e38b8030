// Checkpoint files (see checkpoint.hpp). Format, one item per line:
//   flapir-checkpoint 1
//   config <hash> | max_generations <n> | max_evaluations <n> | generation <n> |
//   evaluations <n> | wall_time <hex float> | sessions <n> | fitness_log_bytes <n> |
//   evaluations_log_bytes <n> | stop_reason <text or -> | hypervolume_reference <k> <v>...
//   population <n>, then n individual lines; archive <n>, then n individual lines
//   refinement none | refinement <evaluations> <algorithm> <improved> <nlopt result>, then
//   the start and best as individual lines
//   checksum <FNV-1a of everything above>
// Individual line: "ind <F> <CR> x <n> <v>... obj <n> <v>... con <n> <v>... ok <0|1> failure <text or ->"
// Numbers are hexadecimal floats without the 0x prefix (std::to_chars): exact round trip.
#include "flapir/io/checkpoint.hpp"

#include <algorithm>
#include <charconv>
#include <cinttypes>
#include <cmath>
#include <limits>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include <unistd.h>

#include "flapir/io/atomic_file.hpp"
#include "flapir/io/input_error.hpp"

namespace flapir::io {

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

constexpr const char* kMagic = "flapir-checkpoint 1";

// Exact hexadecimal form of v without the 0x prefix, e.g. "-1.8e9a3p-1", "inf", "nan".
std::string hex(double v) {
  char buf[40];
  const auto end = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::hex).ptr;
  return std::string(buf, end);
}

std::string one_line(const std::string& text) {
  std::string out = text.empty() ? "-" : text;
  for (char& ch : out)
    if (ch == '\n' || ch == '\r') ch = ' ';
  return out;
}

void put_vector(std::ostream& os, const char* tag, const std::vector<double>& v) {
  os << ' ' << tag << ' ' << v.size();
  for (double d : v) os << ' ' << hex(d);
}

void put_individual(std::ostream& os, const opt::Individual& ind) {
  os << "ind " << hex(ind.f) << ' ' << hex(ind.cr);
  put_vector(os, "x", ind.x);
  put_vector(os, "obj", ind.evaluation.objectives);
  put_vector(os, "con", ind.evaluation.constraints);
  os << " ok " << (ind.evaluation.ok ? 1 : 0) << " failure " << one_line(ind.evaluation.failure)
     << '\n';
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
    ind.x = vector(is, "x");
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
  int line_ = 0;
};

}  // namespace

std::string serialize_checkpoint(const Checkpoint& c) {
  std::ostringstream os;
  os << kMagic << '\n'
     << "config " << c.config_hash << '\n'
     << "max_generations " << c.max_generations << '\n'
     << "max_evaluations " << c.max_evaluations << '\n'
     << "generation " << c.state.generation << '\n'
     << "evaluations " << c.state.evaluations << '\n'
     << "wall_time " << hex(c.wall_time_s) << '\n'
     << "sessions " << c.sessions << '\n'
     << "fitness_log_bytes " << c.fitness_log_bytes << '\n'
     << "evaluations_log_bytes " << c.evaluations_log_bytes << '\n'
     << "stop_reason " << one_line(c.state.stop_reason) << '\n'
     << "hypervolume_reference " << c.hypervolume_reference.size();
  for (double v : c.hypervolume_reference) os << ' ' << hex(v);
  os << '\n' << "population " << c.state.population.size() << '\n';
  for (const opt::Individual& ind : c.state.population) put_individual(os, ind);
  os << "archive " << c.state.archive.size() << '\n';
  for (const opt::Individual& ind : c.state.archive) put_individual(os, ind);
  if (!c.refinement) {
    os << "refinement none\n";
  } else {
    const opt::RefinementResult& r = *c.refinement;
    os << "refinement " << r.evaluations << ' ' << r.algorithm << ' ' << (r.improved ? 1 : 0)
       << ' ' << one_line(r.nlopt_result) << '\n';
    put_individual(os, {r.start_x, r.start, 0.0, 0.0});
    put_individual(os, {r.x, r.best, 0.0, 0.0});
  }
  const std::string body = os.str();
  return body + "checksum " + hash_text(body) + "\n";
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
  if (body.rfind(std::string(kMagic) + "\n", 0) != 0)
    throw InputError(file, 1, "", "not a FlapIR checkpoint of format 1");

  Reader r(body.substr(std::string(kMagic).size() + 1), file);
  Checkpoint c;
  c.config_hash = r.value<std::string>("config");
  c.max_generations = r.value<int>("max_generations");
  c.max_evaluations = r.value<long long>("max_evaluations");
  c.state.generation = r.value<int>("generation");
  c.state.evaluations = r.value<long long>("evaluations");
  {
    std::istringstream is = r.line("wall_time");
    c.wall_time_s = r.number(is, "wall_time");
  }
  c.sessions = r.value<int>("sessions");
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
  std::istringstream is = r.line("refinement");
  std::string first;
  is >> first;
  if (first != "none") {
    opt::RefinementResult res;
    res.evaluations = std::stoi(first);
    int improved = 0;
    is >> res.algorithm >> improved;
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
  fs::remove(tmp);
  fs::create_symlink(target, tmp);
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

}  // namespace flapir::io
