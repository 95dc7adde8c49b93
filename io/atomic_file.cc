#include "io/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <string>
#include <system_error>
#include <vector>

namespace finemotion::io {
namespace {

namespace fs = std::filesystem;

// generic_category().message is the thread-safe spelling of strerror.
std::string Reason(int error) { return std::generic_category().message(error); }

[[noreturn]] void ThrowOutputError(const fs::path& path, const std::string& reason) {
  throw OutputError("cannot write '" + path.string() + "': " + reason);
}

// A name no other writer uses: dot-prefixed so listings hide it, pid for concurrent
// processes, a counter for concurrent threads and repeated writes within one process.
fs::path TemporaryPathFor(const fs::path& target) {
  static std::atomic<unsigned long long> counter{0};
  // Appended piecewise: "." + std::string trips a false -Wrestrict in g++ 12 at -O2.
  std::string name = ".";
  name += target.filename().string();
  name += ".tmp.";
  name += std::to_string(::getpid());
  name += '.';
  name += std::to_string(counter++);
  return target.parent_path() / name;
}

// Closes the descriptor on every path out of StageFile, so an exception never leaks it.
class FileDescriptor {
 public:
  explicit FileDescriptor(int fd) : fd_(fd) {}
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  ~FileDescriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  int get() const { return fd_; }
  // Returns 0 or an errno value: close can report a deferred write error (NFS, quotas).
  int Close() {
    const int result = ::close(fd_);
    fd_ = -1;
    return result == 0 ? 0 : errno;
  }

 private:
  int fd_;
};

// Writes all of `contents`; returns 0 or an errno value.
int WriteBytes(int fd, std::string_view contents) {
  const char* data = contents.data();
  std::size_t remaining = contents.size();
  while (remaining > 0) {
    const ssize_t written = ::write(fd, data, remaining);
    if (written < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    data += written;
    remaining -= static_cast<std::size_t>(written);
  }
  return 0;
}

// Where a write to `path` goes. A symlink to a regular file (or to nothing yet) is followed,
// so the link stays and its target is replaced. An existing target that is no regular file
// (/dev/null, /dev/stdout on a pipe or terminal, a FIFO) cannot be replaced by a rename
// without destroying it, so it is written directly.
struct Target {
  fs::path path;
  bool direct = false;
};

Target ResolveTarget(const fs::path& path) {
  std::error_code error;
  const fs::file_status followed = fs::status(path, error);
  if (!error && fs::exists(followed) && !fs::is_regular_file(followed) &&
      !fs::is_directory(followed)) {
    return {path, true};
  }
  if (fs::is_symlink(fs::symlink_status(path, error))) {
    const fs::path resolved = fs::weakly_canonical(path, error);
    if (!error) return {resolved, false};
  }
  return {path, false};
}

void WriteDirectly(const fs::path& path, std::string_view contents) {
  FileDescriptor fd(::open(path.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC));
  if (fd.get() < 0) ThrowOutputError(path, Reason(errno));
  if (const int error = WriteBytes(fd.get(), contents); error != 0) {
    ThrowOutputError(path, Reason(error));
  }
  if (const int error = fd.Close(); error != 0) ThrowOutputError(path, Reason(error));
}

void RemoveQuietly(const fs::path& path) {
  std::error_code ignored;
  fs::remove(path, ignored);
}

// Writes `contents` to a new temporary beside `target` and makes it durable. Returns the
// temporary's path; on failure removes it and throws OutputError naming `target`.
fs::path StageFile(const fs::path& target, std::string_view contents) {
  if (target.filename().empty()) ThrowOutputError(target, "not a file name");
  // Renaming over a directory would fail only after every file was staged; say so now.
  std::error_code status_error;
  if (fs::is_directory(target, status_error)) ThrowOutputError(target, "is a directory");

  const fs::path temporary = TemporaryPathFor(target);
  // O_EXCL: never write through a file (or symlink) someone else put at that name.
  FileDescriptor fd(::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666));
  if (fd.get() < 0) ThrowOutputError(target, Reason(errno));

  auto fail = [&](int error) {
    RemoveQuietly(temporary);
    ThrowOutputError(target, Reason(error));
  };
  if (const int error = WriteBytes(fd.get(), contents); error != 0) fail(error);
  // Without fsync a crash after the rename can leave the new name pointing at an empty file
  // on some file systems (ext4 delayed allocation), which is what atomic writes prevent.
  if (::fsync(fd.get()) != 0) fail(errno);
  if (const int error = fd.Close(); error != 0) fail(error);
  return temporary;
}

// Makes the renames themselves durable. Best effort: the files are already complete and in
// place, so a failure here is not worth reporting as a failed write.
void SyncFolder(const fs::path& folder) {
  const fs::path name = folder.empty() ? fs::path(".") : folder;
  const int fd = ::open(name.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

// The two public functions share this; it takes views so that a single write does not copy
// its contents.
struct PendingFile {
  const fs::path& path;
  std::string_view contents;
};

void WriteAll(std::span<const PendingFile> files) {
  std::vector<Target> targets;
  targets.reserve(files.size());
  for (const PendingFile& file : files) targets.push_back(ResolveTarget(file.path));

  // Stage every regular file first; then write the direct ones (devices, pipes); rename
  // only when all of that succeeded.
  std::vector<fs::path> temporaries(files.size());
  const auto remove_temporaries = [&temporaries](std::size_t from) {
    for (std::size_t j = from; j < temporaries.size(); ++j) {
      if (!temporaries[j].empty()) RemoveQuietly(temporaries[j]);
    }
  };
  try {
    for (std::size_t i = 0; i < files.size(); ++i) {
      if (!targets[i].direct) temporaries[i] = StageFile(targets[i].path, files[i].contents);
    }
    for (std::size_t i = 0; i < files.size(); ++i) {
      if (targets[i].direct) WriteDirectly(targets[i].path, files[i].contents);
    }
  } catch (const OutputError&) {
    remove_temporaries(0);
    throw;
  }

  // rename(2) within one folder replaces the target in one step. It can still fail here
  // (e.g. the folder was made read-only meanwhile); targets renamed before that point have
  // their new contents and cannot be restored, so the message says how far it got.
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (targets[i].direct) continue;
    std::error_code error;
    fs::rename(temporaries[i], targets[i].path, error);
    if (error) {
      remove_temporaries(i);
      std::string reason = error.message();
      if (i > 0) {
        reason += " (" + std::to_string(i) + " of " + std::to_string(files.size()) +
                  " files were already written)";
      }
      ThrowOutputError(files[i].path, reason);
    }
  }
  for (const Target& target : targets) {
    if (!target.direct) SyncFolder(target.path.parent_path());
  }
}

}  // namespace

void WriteFileAtomically(const fs::path& path, std::string_view contents) {
  const PendingFile file{path, contents};
  WriteAll(std::span<const PendingFile>(&file, 1));
}

void WriteFilesAtomically(std::span<const FileContents> files) {
  std::vector<PendingFile> pending;
  pending.reserve(files.size());
  for (const FileContents& file : files) pending.push_back({file.path, file.contents});
  WriteAll(pending);
}

}  // namespace finemotion::io
