// InputError: the message format shared by every reader.
#include "flapir/io/input_error.hpp"

namespace flapir::io {

namespace {
std::string format(const std::string& file, int line, const std::string& key,
                   const std::string& message) {
  std::string out = file;
  if (line > 0) out.append(":").append(std::to_string(line));
  out.append(": ");
  if (!key.empty()) out.append(key).append(": ");
  out.append(message);
  return out;
}
}  // namespace

InputError::InputError(std::string file, int line, std::string key, std::string message)
    : std::runtime_error(format(file, line, key, message)),
      file_(std::move(file)),
      line_(line),
      key_(std::move(key)),
      message_(std::move(message)) {}

}  // namespace flapir::io
