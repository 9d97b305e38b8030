// Atomic file output: write to a temporary file beside the target, flush, fsync, rename.
#pragma once

#include <string>

namespace flapir::io {

// Replaces `path` with `contents` atomically: readers see the old file or the new one, never
// a partial write. Throws std::runtime_error naming the path on failure (the old file stays).
void write_file_atomically(const std::string& path, const std::string& contents);

}  // namespace flapir::io
