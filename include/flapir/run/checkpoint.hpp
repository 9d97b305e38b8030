// Optimisation checkpoints: the complete state of a run after a generation, as a text file
// with hexadecimal floats (exact round trip), the hash of the config it belongs to and a
// checksum of its contents.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "flapir/io/atomic_file.hpp"
#include "flapir/opt/differential_evolution.hpp"
#include "flapir/opt/local_refinement.hpp"

namespace flapir::run {

struct Checkpoint {
  std::string config_hash;          // hash_text() of the run directory's run.yaml + base_design.yaml
  // The optimiser the run started with (io::algorithm_name), which a resume keeps; empty when
  // not recorded (formats 1 and 2, written before L-SHADE-NLPSR became the default: see
  // RunFiles::settings).
  std::string algorithm;
  int max_generations = 0;          // the run's current limits (resume can extend them)
  long long max_evaluations = 0;
  opt::DeState state;
  std::vector<double> hypervolume_reference;  // minimised objectives; empty until fixed
  std::uint64_t fitness_log_bytes = 0;      // sizes of the logs after this generation's rows:
  std::uint64_t evaluations_log_bytes = 0;  // a resumed run truncates the logs to them
  double wall_time_s = 0.0;                 // summed over all sessions of the run
  int sessions = 1;                         // 1 + number of resumes
  std::optional<opt::RefinementResult> refinement;  // set once the refinement has run
};

// 64-bit FNV-1a of `text`, as 16 hex digits.
std::string hash_text(const std::string& text);

// The checkpoint as text (last line: "checksum <hash of everything before it>").
std::string serialize_checkpoint(const Checkpoint& checkpoint);

// Parses serialize_checkpoint() output. Throws InputError naming `file` and the line for a
// missing or wrong checksum (truncated or edited file), an unknown format version or a
// malformed line.
Checkpoint parse_checkpoint(const std::string& text, const std::string& file);

// Writes `checkpoint` atomically: its text goes to a new file `path`.<hash of the text>, then
// the symlink `path` is renamed to point at it and `path`.prev at the file it pointed at
// before (older files are removed). `path` names a complete checkpoint at every moment.
void write_checkpoint(const Checkpoint& checkpoint, const std::string& path,
                      io::Durability durability = io::Durability::kSynced);

// Reads the checkpoint at `path` (InputError when missing or damaged, as parse_checkpoint).
Checkpoint read_checkpoint(const std::string& path);

}  // namespace flapir::run
