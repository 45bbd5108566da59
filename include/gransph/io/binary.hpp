#pragma once
// Binary serialisation for checkpoints: values and arrays appended to a byte buffer in the
// machine's own representation (a checkpoint is read back by the same build on the same kind of
// machine; the header's layout tag refuses any other), and a reader that names what it was
// reading when the bytes run out. The file ends with an FNV-1a hash of everything before it, so
// a truncated or corrupted file is refused, never half-read.
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "gransph/core/error.hpp"
#include "gransph/core/types.hpp"
#include "gransph/io/files.hpp"

namespace gransph::io {

/// 64-bit FNV-1a of a byte range.
std::uint64_t fnv1a(const char* data, std::size_t n, std::uint64_t h = 0xcbf29ce484222325ull);

/// Types stored as their raw bytes: arithmetic types and fixed-size Eigen matrices of doubles.
template <class T>
concept Raw = std::is_arithmetic_v<T> || std::is_same_v<T, Vec> || std::is_same_v<T, MatD> || std::is_same_v<T, Mat3>;

class BinaryWriter {
 public:
  template <Raw T>
  void put(const T& v) {
    append(&v, sizeof(T));
  }
  template <Raw T>
  void put(const std::vector<T>& v) {
    put<std::uint64_t>(v.size());
    if (!v.empty()) append(v.data(), v.size() * sizeof(T));
  }
  /// The first n entries of v (the real particles of a particle array).
  template <Raw T>
  void put_prefix(const std::vector<T>& v, std::size_t n) {
    put<std::uint64_t>(n);
    if (n) append(v.data(), n * sizeof(T));
  }
  void put(const std::string& s) {
    put<std::uint64_t>(s.size());
    append(s.data(), s.size());
  }
  const std::string& bytes() const { return buf_; }
  /// Empty the buffer, keeping its capacity (a writer reused for every snapshot of a run).
  void clear() { buf_.clear(); }

 private:
  void append(const void* p, std::size_t n) { buf_.append(static_cast<const char*>(p), n); }
  std::string buf_;
};

class BinaryReader {
 public:
  /// `what`: the file, for messages.
  BinaryReader(std::string bytes, std::string what) : buf_(std::move(bytes)), what_(std::move(what)) {}
  template <Raw T>
  T get(const char* field) {
    T v;
    take(&v, sizeof(T), field);
    return v;
  }
  template <Raw T>
  std::vector<T> get_vector(const char* field) {
    const auto n = count(field, sizeof(T));
    std::vector<T> v(n);
    if (n) take(v.data(), n * sizeof(T), field);
    return v;
  }
  /// Read an array into the first entries of v (which must already hold exactly n of them).
  template <Raw T>
  void get_prefix(std::vector<T>& v, std::size_t n, const char* field) {
    const auto m = count(field, sizeof(T));
    if (m != n) fail(field, "holds " + std::to_string(m) + " entries, the case makes " + std::to_string(n));
    if (n) take(v.data(), n * sizeof(T), field);
  }
  std::string get_string(const char* field) {
    const auto n = count(field, 1);
    std::string s(n, '\0');
    if (n) take(s.data(), n, field);
    return s;
  }
  bool at_end() const { return pos_ == buf_.size(); }
  [[noreturn]] void fail(const char* field, const std::string& why) const {
    throw InputError(what_ + ": checkpoint field '" + field + "' " + why);
  }

 private:
  std::size_t count(const char* field, std::size_t size) {
    const auto n = get<std::uint64_t>(field);
    if (n > (buf_.size() - pos_) / size)
      fail(field, "claims " + std::to_string(n) + " entries: more than the file holds");
    return static_cast<std::size_t>(n);
  }
  void take(void* p, std::size_t n, const char* field) {
    if (buf_.size() - pos_ < n) fail(field, "is cut short: the file ends at byte " + std::to_string(buf_.size()));
    std::memcpy(p, buf_.data() + pos_, n);
    pos_ += n;
  }
  std::string buf_, what_;
  std::size_t pos_ = 0;
};

}  // namespace gransph::io
