// The one error type for bad input files: which file, which line, which key, what was expected.
#pragma once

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

}  // namespace flapir::io
