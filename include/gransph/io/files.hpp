#pragma once
// Checked file output. Every byte gransph writes goes through these: a write that fails (a full
// disk, a file-size limit, a directory removed mid-run) throws IoError naming the file and the
// system's reason, and never leaves a partial file looking complete. Whole files go to a
// temporary beside the target and are renamed over it; appended files (histories, probes) are
// cut back to their last complete row when a row cannot be written whole.
#include <cstdint>
#include <string>

namespace gransph::io {

/// The whole file; throws InputError naming it if it cannot be read.
std::string read_file(const std::string& path);

/// Write `text` to path through a temporary file and a rename: a reader sees the old file or
/// the new one, never part of either. On failure the temporary is removed and IoError thrown.
void write_atomically(const std::string& path, const std::string& text);

/// The same, and durable: the file and its directory are synced (fsync) before it returns, so
/// a crash of the machine right after leaves the new file. For checkpoints.
void write_durably(const std::string& path, const std::string& bytes);

/// A file written by appending whole records (rows), each with one system call. A record that
/// cannot be written whole is taken back (the file cut to its length before the record) and
/// IoError thrown, so the file always ends on a complete record.
class AppendFile {
 public:
  AppendFile() = default;
  /// Open path for appending; `truncate`: start it empty. Throws IoError if it cannot be opened.
  AppendFile(const std::string& path, bool truncate);
  AppendFile(AppendFile&& o) noexcept;
  AppendFile& operator=(AppendFile&& o) noexcept;
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;
  ~AppendFile();

  void append(const std::string& record);
  /// Bytes in the file (all complete records).
  std::uint64_t size() const { return size_; }
  const std::string& path() const { return path_; }

 private:
  int fd_ = -1;
  std::uint64_t size_ = 0;
  std::string path_;
};

}  // namespace gransph::io
