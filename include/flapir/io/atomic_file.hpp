// Whole files: atomic output (write to a temporary file beside the target, flush, fsync,
// rename), reading (of any file, and of input files with their checks), and syncing.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace flapir::io {

// kSynced: the contents reach the disk (fsync) before the rename, so the new file survives
// the loss of the machine; kUnsynced: the rename is still atomic for any reader and survives
// the process being killed, but a machine crash may leave the old file.
enum class Durability { kSynced, kUnsynced };

// Replaces `path` with `contents` atomically: readers see the old file or the new one, never
// a partial write. Throws std::runtime_error naming the path on failure (the old file stays).
void write_file_atomically(const std::string& path, const std::string& contents,
                           Durability durability = Durability::kSynced);

// The contents of the file at `path`, or nullopt when it cannot be opened.
std::optional<std::string> read_file(const std::string& path);

// Largest input files read: YAML design and run files, and polar or motion-table files.
inline constexpr std::uintmax_t kMaxYamlFileBytes = 4u << 20;
inline constexpr std::uintmax_t kMaxTableFileBytes = 16u << 20;

// The contents of the input file at `path` (`what` names it in messages, e.g. "polar file").
// Throws InputError naming the path when it is missing, is not a regular file (a directory),
// is larger than `max_bytes` (before reading it), or cannot be read.
std::string read_input_file(const std::string& path, const std::string& what,
                            std::uintmax_t max_bytes);


// Makes what was written to the file or directory `path` (a directory: its entries, e.g.
// renames) reach the disk. Throws std::runtime_error naming the path on failure.
void sync_path(const std::string& path);

}  // namespace flapir::io
