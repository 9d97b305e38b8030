// Checkpoints: exact round trip, and every truncation or corruption refused with its line.
#include "flapir/run/checkpoint.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "flapir/io/input_error.hpp"
#include "flapir/opt/random.hpp"
#include "test_support.hpp"

namespace flapir::run {
using io::InputError;
namespace {

namespace fs = std::filesystem;

Checkpoint sample() {
  Checkpoint c;
  c.config_hash = hash_text("run.yaml + base_design.yaml");
  c.algorithm = "lshade_nlpsr";
  c.max_generations = 40;
  c.max_evaluations = 5000;
  c.state.generation = 17;
  c.state.evaluations = 720;
  c.state.stop_reason = "";
  c.hypervolume_reference = {0.25, -1.0 / 3.0};
  c.fitness_log_bytes = 12345;
  c.evaluations_log_bytes = 678901;
  c.wall_time_s = 12.375;
  c.sessions = 2;
  c.state.memory_f = {0.3, 0.45, 0.9};
  c.state.memory_cr = {0.8, opt::kTerminalCr, 0.9};
  c.state.memory_slot = 1;
  opt::Random rng(5, 0, 0);
  for (int i = 0; i < 6; ++i) {
    opt::Individual ind;
    for (int j = 0; j < 3; ++j) ind.x.push_back(rng.uniform(-1e3, 1e3) * std::pow(10.0, -j * 7));
    ind.evaluation.objectives = {rng.normal(), -0.0};
    ind.evaluation.constraints = {rng.normal() * 1e-300, std::numeric_limits<double>::denorm_min()};
    ind.f = rng.uniform();
    ind.cr = rng.uniform();
    if (i == 4) {
      ind.evaluation.ok = false;
      ind.evaluation.failure = "lifting line did not converge\non 3 steps";
      ind.evaluation.objectives = {std::numeric_limits<double>::quiet_NaN(),
                                   std::numeric_limits<double>::infinity()};
    }
    (i % 2 ? c.state.archive : c.state.population).push_back(ind);
  }
  opt::RefinementResult r;
  r.start_x = c.state.population[0].x;
  r.start = c.state.population[0].evaluation;
  r.x = c.state.population[1].x;
  r.best = c.state.population[1].evaluation;
  r.evaluations = 88;
  r.algorithm = "COBYLA";
  r.nlopt_result = "FAILURE (bad things)";
  r.improved = true;
  c.refinement = r;
  return c;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_same(const std::vector<double>& a, const std::vector<double>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(same_bits(a[i], b[i])) << a[i] << " " << b[i];
}

void expect_same(const opt::Individual& a, const opt::Individual& b) {
  expect_same(a.x, b.x);
  expect_same(a.evaluation.objectives, b.evaluation.objectives);
  expect_same(a.evaluation.constraints, b.evaluation.constraints);
  EXPECT_EQ(a.evaluation.ok, b.evaluation.ok);
  EXPECT_TRUE(same_bits(a.f, b.f));
  EXPECT_TRUE(same_bits(a.cr, b.cr));
}

TEST(Checkpoint, RoundTripsBitForBit) {
  const Checkpoint a = sample();
  const Checkpoint b = parse_checkpoint(serialize_checkpoint(a), "ck");
  EXPECT_EQ(b.config_hash, a.config_hash);
  EXPECT_EQ(b.algorithm, "lshade_nlpsr");
  EXPECT_EQ(b.max_generations, 40);
  EXPECT_EQ(b.max_evaluations, 5000);
  EXPECT_EQ(b.state.generation, 17);
  EXPECT_EQ(b.state.evaluations, 720);
  EXPECT_EQ(b.fitness_log_bytes, 12345u);
  EXPECT_EQ(b.evaluations_log_bytes, 678901u);
  EXPECT_EQ(b.sessions, 2);
  EXPECT_EQ(b.wall_time_s, 12.375);
  expect_same(b.hypervolume_reference, a.hypervolume_reference);
  ASSERT_EQ(b.state.population.size(), 3u);
  ASSERT_EQ(b.state.archive.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    expect_same(a.state.population[i], b.state.population[i]);
    expect_same(a.state.archive[i], b.state.archive[i]);
  }
  expect_same(b.state.memory_f, a.state.memory_f);
  expect_same(b.state.memory_cr, a.state.memory_cr);
  EXPECT_EQ(b.state.memory_slot, 1);
  // The failure text survives, with its line break flattened.
  EXPECT_EQ(b.state.population[2].evaluation.failure, "lifting line did not converge on 3 steps");
  ASSERT_TRUE(b.refinement.has_value());
  EXPECT_EQ(b.refinement->algorithm, "COBYLA");
  EXPECT_EQ(b.refinement->nlopt_result, "FAILURE (bad things)");
  EXPECT_EQ(b.refinement->evaluations, 88);
  EXPECT_TRUE(b.refinement->improved);
  expect_same(b.refinement->x, a.refinement->x);
  // Serialising again gives the same text.
  EXPECT_EQ(serialize_checkpoint(b), serialize_checkpoint(a));
}

// A checkpoint of format 1 (written before jSO and L-SHADE: no memory line) still reads, as a
// classic DE state.
TEST(Checkpoint, ReadsFormat1) {
  Checkpoint a = sample();
  a.algorithm.clear();
  a.state.memory_f.clear();
  a.state.memory_cr.clear();
  a.state.memory_slot = 0;
  std::string text = serialize_checkpoint(a);
  text = text.substr(0, text.rfind("checksum "));
  text.replace(text.find("flapir-checkpoint 3"), 19, "flapir-checkpoint 1");
  text.erase(text.find("algorithm -\n"), 12);
  text.erase(text.find("memory 0 0\n"), 11);
  text += "checksum " + hash_text(text) + "\n";
  const Checkpoint b = parse_checkpoint(text, "ck");
  EXPECT_EQ(b.state.generation, 17);
  EXPECT_TRUE(b.state.memory_f.empty());
  ASSERT_EQ(b.state.population.size(), 3u);
  expect_same(a.state.population[2], b.state.population[2]);
  EXPECT_EQ(serialize_checkpoint(b), serialize_checkpoint(a));
}

// A checkpoint of format 2 (written before L-SHADE-NLPSR: no algorithm line) reads with the
// algorithm not recorded (RunFiles::settings then takes L-SHADE for the default); one that
// names an unknown optimiser is refused with its line.
TEST(Checkpoint, ReadsFormat2AndRefusesAnUnknownAlgorithm) {
  const Checkpoint a = sample();
  std::string text = serialize_checkpoint(a);
  text = text.substr(0, text.rfind("checksum "));
  text.replace(text.find("flapir-checkpoint 3"), 19, "flapir-checkpoint 2");
  text.erase(text.find("algorithm lshade_nlpsr\n"), 23);
  const Checkpoint b = parse_checkpoint(text + "checksum " + hash_text(text) + "\n", "ck");
  EXPECT_EQ(b.algorithm, "");
  expect_same(b.state.memory_f, a.state.memory_f);
  EXPECT_EQ(b.state.evaluations, 720);

  std::string unknown = serialize_checkpoint(a);
  unknown = unknown.substr(0, unknown.rfind("checksum "));
  unknown.replace(unknown.find("lshade_nlpsr"), 12, "lshade_xyz");
  try {
    parse_checkpoint(unknown + "checksum " + hash_text(unknown) + "\n", "ck");
    FAIL() << "an unknown algorithm was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_NE(std::string(e.what()).find("unknown optimiser 'lshade_xyz'"), std::string::npos)
        << e.what();
  }
}

TEST(Checkpoint, EveryTruncationIsRefused) {
  const std::string text = serialize_checkpoint(sample());
  for (std::size_t cut = 0; cut < text.size() - 1; cut += 7) {
    SCOPED_TRACE(cut);
    EXPECT_THROW(parse_checkpoint(text.substr(0, cut), "ck"), InputError);
  }
}

TEST(Checkpoint, AnyChangedByteIsRefusedWithTheChecksumLine) {
  const std::string text = serialize_checkpoint(sample());
  const std::size_t checksum_at = text.rfind("checksum ");
  for (std::size_t at = 0; at < checksum_at; at += 13) {
    std::string bad = text;
    bad[at] = bad[at] == '1' ? '2' : '1';
    try {
      parse_checkpoint(bad, "ck");
      ADD_FAILURE() << "change at byte " << at << " not detected";
    } catch (const InputError& e) {
      EXPECT_EQ(e.key(), "checksum") << e.what();
      EXPECT_NE(std::string(e.what()).find("corrupt"), std::string::npos) << e.what();
    }
  }
}

TEST(Checkpoint, WritingKeepsThePreviousOne) {
  const fs::path dir = test::scratch_directory();
  const std::string path = (dir / "checkpoint").string();
  Checkpoint c = sample();
  write_checkpoint(c, path);
  EXPECT_FALSE(fs::exists(path + ".prev"));
  c.state.generation = 18;
  write_checkpoint(c, path, io::Durability::kUnsynced);
  EXPECT_EQ(read_checkpoint(path).state.generation, 18);
  EXPECT_EQ(read_checkpoint(path + ".prev").state.generation, 17);
  // A third write drops the oldest; only two checkpoints and their links remain (no
  // temporary files).
  c.state.generation = 19;
  write_checkpoint(c, path, io::Durability::kUnsynced);
  EXPECT_EQ(read_checkpoint(path + ".prev").state.generation, 18);
  int files = 0, links = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    links += e.is_symlink() ? 1 : 0;
    files += !e.is_symlink() && e.is_regular_file() ? 1 : 0;
  }
  EXPECT_EQ(files, 2);
  EXPECT_EQ(links, 2);
  // A damaged file names itself.
  std::ofstream(path, std::ios::app) << "x";
  try {
    read_checkpoint(path);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
  }
  EXPECT_THROW(read_checkpoint((dir / "none").string()), InputError);
}

}  // namespace
}  // namespace flapir::run
