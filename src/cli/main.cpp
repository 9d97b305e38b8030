// flapir: the command line. Exit codes: 0 success, 1 run failure (non-finite result, cannot
// write output), 2 bad input (usage, design or polar file).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "flapir/flapping_mav.hpp"
#include "flapir/io/atomic_file.hpp"
#include "flapir/io/config_loader.hpp"
#include "flapir/io/input_error.hpp"
#include "flapir/io/results_writer.hpp"

namespace fs = std::filesystem;

namespace {

constexpr int kExitRunFailure = 1;
constexpr int kExitBadInput = 2;

int run_simulate(const std::string& config, std::string out_dir) {
  const flapir::io::LoadedDesign loaded = flapir::io::load_design(config);
  for (const std::string& note : loaded.notes) std::fprintf(stderr, "note: %s\n", note.c_str());
  if (out_dir.empty()) out_dir = (fs::path("results") / fs::path(config).stem()).string();
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) {
    std::fprintf(stderr, "flapir: cannot create output directory %s: %s\n", out_dir.c_str(),
                 ec.message().c_str());
    return kExitRunFailure;
  }
  flapir::FlappingMAV mav(loaded.design);
  flapir::History history;
  const flapir::Summary summary = mav.simulate(&history);
  const fs::path dir(out_dir);
  flapir::io::write_file_atomically((dir / "history.csv").string(),
                                    flapir::io::history_csv(history));
  flapir::io::write_file_atomically((dir / "summary.yaml").string(),
                                    flapir::io::summary_yaml(summary, config));
  flapir::io::write_design(loaded.design, (dir / "design.yaml").string());
  std::printf("%s", flapir::io::summary_table(summary).c_str());
  std::printf("wrote %s/{history.csv, summary.yaml, design.yaml}\n", out_dir.c_str());
  if (!summary.finite) {
    std::fprintf(stderr, "flapir: the simulation produced non-finite loads\n");
    return kExitRunFailure;
  }
  if (summary.lifting_line_failures > 0)
    std::fprintf(stderr, "warning: the lifting line did not converge on %d steps\n",
                 summary.lifting_line_failures);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"FlapIR: indicial-response blade-element aerodynamics of flapping wings"};
  app.require_subcommand(1);
  std::string config, out_dir;
  CLI::App* simulate = app.add_subcommand("simulate", "run one design from a YAML file");
  simulate->add_option("config", config, "design file (YAML)")->required();
  simulate->add_option("-o,--output", out_dir, "output directory (default results/<config name>)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitBadInput;
  }
  try {
    if (*simulate) return run_simulate(config, out_dir);
  } catch (const flapir::io::InputError& e) {
    std::fprintf(stderr, "flapir: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "flapir: invalid design: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "flapir: %s\n", e.what());
    return kExitRunFailure;
  }
  return 0;
}
