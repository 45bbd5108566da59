#pragma once
// The frame of a checkpoint file (RUN_DIR/checkpoint.bin):
//   "GRANSPH-CHECKPOINT-2\n", then in the binary layout of io/binary.hpp: an endianness probe,
//   the layout (sizeof Vec, sizeof Mat3), the gransph version, the run's input files (absolute
//   path and FNV-1a hash of each: the case file first, then the material files it reads) and its
//   --set overrides; then the run's own state (the caller's body); last the FNV-1a hash of all
//   the bytes before it.
// A checkpoint is read back only by the build and the inputs that wrote it.
#include <cstdint>
#include <string>
#include <vector>

#include "gransph/io/binary.hpp"

namespace gransph::io {

/// An input file of the run and the FNV-1a hash of its text when the run started.
struct InputFile {
  std::string path;  ///< absolute
  std::uint64_t hash = 0;
};

/// The FNV-1a hash of the file's text; throws InputError if it cannot be read.
std::uint64_t file_hash(const std::string& path);

/// Each path with the hash of its text.
std::vector<InputFile> hash_inputs(const std::vector<std::string>& paths);

/// What a checkpoint says about the case it came from.
struct CheckpointHeader {
  std::vector<InputFile> inputs;  ///< inputs[0] the case file
  std::vector<std::string> overrides;
};

/// Start a checkpoint: the header's fields into w (the run's state follows).
void put_checkpoint_header(BinaryWriter& w, const CheckpointHeader& h);

/// The file's bytes: the magic, w's bytes, and the hash of both.
std::string seal_checkpoint(const BinaryWriter& w);

/// Check the file's frame (magic, layout, version, hash) and read its header into h; the reader
/// returned is left at the run's state. Throws InputError naming the file and what is wrong.
BinaryReader open_checkpoint(const std::string& path, CheckpointHeader& h);

}  // namespace gransph::io
