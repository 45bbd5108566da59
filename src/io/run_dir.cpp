#include "gransph/io/run_dir.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <utility>

#include "gransph/core/error.hpp"

namespace fs = std::filesystem;

namespace gransph::io {

DirLock::DirLock(const fs::path& dir) {
  const fs::path f = dir / ".lock";
  fd_ = ::open(f.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw InputError("output directory " + dir.string() + ": cannot open its lock file: " + std::strerror(errno));
  struct flock l {};
  l.l_type = F_WRLCK;
  l.l_whence = SEEK_SET;
  if (::fcntl(fd_, F_SETLK, &l) == 0) return;
  struct flock q {};
  q.l_type = F_WRLCK;
  q.l_whence = SEEK_SET;
  const bool known = ::fcntl(fd_, F_GETLK, &q) == 0 && q.l_type != F_UNLCK;
  ::close(fd_);
  fd_ = -1;
  throw InputError(dir.string() + " is in use by " +
                   (known ? "pid " + std::to_string(q.l_pid) : std::string("another run")));
}

DirLock::DirLock(DirLock&& o) noexcept : fd_(std::exchange(o.fd_, -1)) {}

DirLock& DirLock::operator=(DirLock&& o) noexcept {
  std::swap(fd_, o.fd_);
  return *this;
}

DirLock::~DirLock() {
  if (fd_ >= 0) ::close(fd_);
}

namespace {

/// Whether the directory holds anything but its lock file.
bool holds_files(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename() != ".lock") return true;
  return false;
}

}  // namespace

void check_run_dir(const fs::path& dir, bool force) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) {
    // The nearest existing ancestor must be a writable directory.
    fs::path up = fs::absolute(dir).parent_path();
    while (!up.empty() && !fs::exists(up, ec) && up != up.parent_path()) up = up.parent_path();
    if (!fs::is_directory(up, ec))
      throw InputError("output directory " + dir.string() + " cannot be created: " + up.string() +
                       " is not a directory");
    if (::access(up.c_str(), W_OK) != 0)
      throw InputError("output directory " + dir.string() + " cannot be created: " + up.string() + " is not writable");
    return;
  }
  if (!fs::is_directory(dir)) throw InputError("output path " + dir.string() + " exists and is not a directory");
  if (::access(dir.c_str(), W_OK) != 0) throw InputError("output directory " + dir.string() + " is not writable");
  if (holds_files(dir) && !force)
    throw InputError("output directory " + dir.string() +
                     " holds a previous run; choose another --out, pass --force to replace it, or --restart it");
}

void create_run_dir(const fs::path& dir, DirLock& lock) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError("cannot create output directory " + dir.string() + ": " + ec.message());
  if (!lock.held()) lock = DirLock(dir);
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename() != ".lock") {
      fs::remove_all(e.path(), ec);
      if (ec) throw InputError("cannot clear output directory " + dir.string() + ": " + ec.message());
    }
  fs::create_directories(dir / "frames", ec);
  if (ec) throw InputError("cannot create output directory " + dir.string() + ": " + ec.message());
}

}  // namespace gransph::io
