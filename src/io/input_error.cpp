// InputError: the message format shared by every reader.
#include "flapir/io/input_error.hpp"

#include <filesystem>
#include <fstream>
#include <iterator>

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

std::string read_input_file(const std::string& path, const std::string& what,
                            std::uintmax_t max_bytes) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) throw InputError(path, 0, "", what + " not found");
  if (fs::is_directory(status))
    throw InputError(path, 0, "", "is a directory; expected the " + what);
  if (!fs::is_regular_file(status)) throw InputError(path, 0, "", "is not a regular file; expected the " + what);
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw InputError(path, 0, "", "cannot read the " + what + ": " + ec.message());
  if (size > max_bytes)
    throw InputError(path, 0, "",
                     "the " + what + " is " + std::to_string(size >> 20) +
                         " MiB; at most " + std::to_string(max_bytes >> 20) + " MiB is read");
  std::ifstream in(path, std::ios::binary);
  std::string text(static_cast<std::size_t>(size), '\0');
  if (!in || !in.read(text.data(), static_cast<std::streamsize>(size)))
    throw InputError(path, 0, "", "cannot read the " + what);
  return text;
}

}  // namespace flapir::io
