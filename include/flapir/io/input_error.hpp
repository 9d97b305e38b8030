// The one error type for bad input files: which file, which line, which key, what was expected.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace flapir::io {

// Thrown by every reader for input that cannot be used. what() reads
// "FILE:LINE: KEY: MESSAGE" (LINE 1-based; 0 and KEY empty when they do not apply).
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, int line, std::string key, std::string message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& key() const { return key_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  int line_;
  std::string key_, message_;
};

// Largest input files read: YAML design and run files, and polar or motion-table files.
inline constexpr std::uintmax_t kMaxYamlFileBytes = 4u << 20;
inline constexpr std::uintmax_t kMaxTableFileBytes = 16u << 20;

// The contents of the input file at `path` (`what` names it in messages, e.g. "polar file").
// Throws InputError naming the path when it is missing, is not a regular file (a directory),
// is larger than `max_bytes` (before reading it), or cannot be read.
std::string read_input_file(const std::string& path, const std::string& what,
                            std::uintmax_t max_bytes);

}  // namespace flapir::io
