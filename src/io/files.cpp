#include "gransph/io/files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

#include "gransph/core/error.hpp"

namespace gransph::io {
namespace {

/// "no space left on device while writing PATH" (the system's reason, in its words).
[[noreturn]] void fail(const char* what, const std::string& path, int err) {
  std::string reason = std::strerror(err);
  if (!reason.empty()) reason[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(reason[0])));
  throw IoError(reason + " while " + what + " " + path);
}

/// Write all of bytes to fd; false (errno set) if the system took less.
bool write_all(int fd, const char* data, std::size_t n) {
  std::size_t done = 0;
  while (done < n) {
    const ssize_t w = ::write(fd, data + done, n - done);
    if (w < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    if (w == 0) {
      errno = ENOSPC;
      return false;
    }
    done += static_cast<std::size_t>(w);
  }
  return true;
}

void write_whole(const std::string& path, const std::string& bytes, bool durable) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("creating", tmp, errno);
  // The first step that fails, and the file it names (the rename names the target).
  int err = 0;
  const char* what = "writing";
  const std::string* on = &tmp;
  if (!write_all(fd, bytes.data(), bytes.size()))
    err = errno;
  else if (durable && ::fsync(fd) != 0)
    err = errno, what = "syncing";
  if (::close(fd) != 0 && err == 0) err = errno, what = "closing";
  if (err == 0 && std::rename(tmp.c_str(), path.c_str()) != 0) err = errno, what = "renaming onto", on = &path;
  if (err != 0) {
    ::unlink(tmp.c_str());
    fail(what, *on, err);
  }
  if (!durable) return;
  const auto dir = std::filesystem::path(path).parent_path();
  const int dfd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

}  // namespace

std::string read_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError("cannot read " + path + ": it is a directory");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError("cannot read " + path);
  std::ostringstream s;
  s << f.rdbuf();
  if (f.bad()) throw InputError("cannot read " + path);
  return s.str();
}

void write_atomically(const std::string& path, const std::string& text) { write_whole(path, text, false); }

void write_durably(const std::string& path, const std::string& bytes) { write_whole(path, bytes, true); }

AppendFile::AppendFile(const std::string& path, bool truncate) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC | (truncate ? O_TRUNC : 0), 0644);
  if (fd_ < 0) fail("opening", path, errno);
  struct stat st {};
  if (::fstat(fd_, &st) != 0) fail("opening", path, errno);
  size_ = static_cast<std::uint64_t>(st.st_size);
}

AppendFile::AppendFile(AppendFile&& o) noexcept
    : fd_(std::exchange(o.fd_, -1)), size_(o.size_), path_(std::move(o.path_)) {}

AppendFile& AppendFile::operator=(AppendFile&& o) noexcept {
  std::swap(fd_, o.fd_);
  std::swap(size_, o.size_);
  std::swap(path_, o.path_);
  return *this;
}

AppendFile::~AppendFile() {
  if (fd_ >= 0) ::close(fd_);
}

void AppendFile::append(const std::string& record) {
  if (fd_ < 0) throw IoError("writing " + path_ + ": the file is not open");
  if (write_all(fd_, record.data(), record.size())) {
    size_ += record.size();
    return;
  }
  const int err = errno;
  // Take the partial record back (ftruncate's result must be used: a cast does not do it).
  if (::ftruncate(fd_, static_cast<off_t>(size_)) != 0) {
    // Nothing more can be done here: a restart's length check sees the file as it is.
  }
  fail("writing", path_, err);
}

}  // namespace gransph::io
