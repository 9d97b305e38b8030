// Running the flapir executable from tests, as a user runs it.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "test_support.hpp"

namespace flapir::test {

struct CommandResult {
  int code;  // exit code; 128 + n when killed by signal n
  std::string out, err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Runs `flapir ARGS` through the shell, capturing stdout and stderr in the test's scratch
// directory.
inline CommandResult flapir(const std::string& args) {
  const std::filesystem::path dir = scratch_directory();
  const std::string cmd = std::string(FLAPIR_BINARY) + " " + args + " > " + (dir / "out").string() +
                          " 2> " + (dir / "err").string();
  const int status = std::system(cmd.c_str());
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return {code, slurp(dir / "out"), slurp(dir / "err")};
}

}  // namespace flapir::test
