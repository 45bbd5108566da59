#pragma once
// The output directory of a run: who may write it (an exclusive lock for the life of a run), and
// whether it may be used (a new directory under a writable parent, or an empty one, or a previous
// run that --force replaces).
#include <filesystem>

namespace gransph::io {

/// An exclusive lock (fcntl) on DIR/.lock for the life of a run: a second run, a --force or a
/// --restart on the same directory is refused while the first runs (two runs 50 ms apart on one
/// --out each ended rc 0 with the other's files mixed in). The file stays empty, so finished runs
/// compare byte for byte; --force clears everything else. Throws InputError naming the holder.
class DirLock {
 public:
  DirLock() = default;
  explicit DirLock(const std::filesystem::path& dir);
  DirLock(DirLock&& o) noexcept;
  DirLock& operator=(DirLock&& o) noexcept;
  DirLock(const DirLock&) = delete;
  DirLock& operator=(const DirLock&) = delete;
  ~DirLock();
  bool held() const { return fd_ >= 0; }

 private:
  int fd_ = -1;
};

/// Refuse an output directory that cannot take the run, writing nothing: its nearest existing
/// ancestor must be a writable directory, and an existing one must be empty unless `force`.
void check_run_dir(const std::filesystem::path& dir, bool force);

/// Empty (or create) the checked output directory, locked for this run (its lock file kept),
/// with its frames/ subdirectory.
void create_run_dir(const std::filesystem::path& dir, DirLock& lock);

}  // namespace gransph::io
