#include "gransph/io/checkpoint_file.hpp"

#include <cstring>

#include "gransph/core/error.hpp"
#include "gransph/core/types.hpp"
#include "gransph/io/files.hpp"

namespace gransph::io {
namespace {

constexpr char kMagic[] = "GRANSPH-CHECKPOINT-2\n";
constexpr std::uint64_t kEndianProbe = 0x0102030405060708ull;
constexpr std::uint32_t kLayout = sizeof(Vec) * 100 + sizeof(Mat3);

}  // namespace

std::uint64_t file_hash(const std::string& path) {
  const std::string t = read_file(path);
  return fnv1a(t.data(), t.size());
}

std::vector<InputFile> hash_inputs(const std::vector<std::string>& paths) {
  std::vector<InputFile> out;
  for (const auto& path : paths) out.push_back({path, file_hash(path)});
  return out;
}

void put_checkpoint_header(BinaryWriter& w, const CheckpointHeader& h) {
  w.put(kEndianProbe);
  w.put<std::uint32_t>(kLayout);
  w.put(std::string(GRANSPH_VERSION));
  w.put<std::uint64_t>(h.inputs.size());
  for (const auto& f : h.inputs) {
    w.put(f.path);
    w.put(f.hash);
  }
  w.put<std::uint64_t>(h.overrides.size());
  for (const auto& s : h.overrides) w.put(s);
}

std::string seal_checkpoint(const BinaryWriter& w) {
  std::string bytes = std::string(kMagic) + w.bytes();
  const std::uint64_t hash = fnv1a(bytes.data(), bytes.size());
  bytes.append(reinterpret_cast<const char*>(&hash), sizeof hash);
  return bytes;
}

BinaryReader open_checkpoint(const std::string& path, CheckpointHeader& h) {
  std::string bytes = read_file(path);
  const std::size_t m = sizeof kMagic - 1;
  if (bytes.size() < m + 8 || bytes.compare(0, m, kMagic) != 0)
    throw InputError(path + ": not a gransph checkpoint (wrong magic)");
  std::uint64_t stored;
  std::memcpy(&stored, bytes.data() + bytes.size() - 8, 8);
  if (fnv1a(bytes.data(), bytes.size() - 8) != stored)
    throw InputError(path + ": checkpoint is corrupt (its hash does not match its contents)");
  bytes.resize(bytes.size() - 8);
  BinaryReader r(bytes.substr(m), path);
  if (r.get<std::uint64_t>("endianness") != kEndianProbe || r.get<std::uint32_t>("layout") != kLayout)
    throw InputError(path + ": checkpoint written on a machine with another byte order or layout");
  const std::string version = r.get_string("version");
  if (version != GRANSPH_VERSION)
    throw InputError(path + ": checkpoint written by gransph " + version + ", this is " + GRANSPH_VERSION);
  const auto ni = r.get<std::uint64_t>("inputs");
  for (std::uint64_t k = 0; k < ni; ++k) {
    InputFile f;
    f.path = r.get_string("input path");
    f.hash = r.get<std::uint64_t>("input hash");
    h.inputs.push_back(std::move(f));
  }
  if (h.inputs.empty()) r.fail("inputs", "lists no case file");
  const auto n = r.get<std::uint64_t>("overrides");
  for (std::uint64_t k = 0; k < n; ++k) h.overrides.push_back(r.get_string("override"));
  return r;
}

}  // namespace gransph::io
