#pragma once
// Atomic file output: a file is written to a temporary in the same folder and renamed over
// its target, so a reader or an interrupted run never sees a half-written file, and an
// existing file is replaced only by complete new contents. A symlink is followed (the link
// stays, its target is replaced); an existing target that is not a regular file — /dev/null,
// /dev/stdout on a pipe or terminal, a FIFO — cannot be replaced and is written directly.

#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

namespace finemotion::io {

// A file could not be written (folder missing, no permission, disk full). The message names
// the path and the reason. The CLI reports it as a usage error (exit 2).
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct FileContents {
  std::filesystem::path path;
  std::string contents;
};

// Writes one file atomically. Throws OutputError; on failure the target is untouched and no
// temporary is left behind.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view contents);

// Writes several files as one step: every temporary is written and flushed first, and only
// when all succeeded are they renamed over their targets. If any fails, all temporaries are
// removed and no target changes. Throws OutputError.
void WriteFilesAtomically(std::span<const FileContents> files);

}  // namespace finemotion::io
