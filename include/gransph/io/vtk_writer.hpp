#pragma once
// VTK XML PolyData frames (.vtp, binary, zlib-compressed, written by VTK's own writer) and the
// .pvd series that ParaView opens as one time-dependent data set. Files are written to a
// temporary name and renamed, so a killed run leaves only complete files.
#include <string>
#include <vector>

#include "gransph/io/files.hpp"
#include "gransph/materials/material.hpp"
#include "gransph/particles/particle_set.hpp"

namespace gransph::io {

/// Write the real particles with their point data: velocity, acceleration, stress (symmetric
/// tensor, 6 components XX YY ZZ XY YZ XZ), pressure, von_mises, density, mass, smoothing_length,
/// internal_energy, body_id, material_id, and every field of every body's StateBlock
/// (NaN where a particle's body does not carry it).
void write_vtp(const std::string& path, const particles::ParticleSet& p);

/// A .pvd collection kept up to date after each frame.
class PvdSeries {
 public:
  explicit PvdSeries(std::string path) : path_(std::move(path)) {}
  /// Record a frame (path relative to the .pvd's directory) and rewrite the .pvd atomically.
  void add(double time, const std::string& relative_frame);
  /// The frames recorded so far (time, path), e.g. for a checkpoint.
  const std::vector<std::pair<double, std::string>>& frames() const { return frames_; }
  /// Replace the recorded frames (a restart) and rewrite the .pvd.
  void reset(std::vector<std::pair<double, std::string>> frames);

 private:
  void write() const;
  std::string path_;
  std::vector<std::pair<double, std::string>> frames_;
};

}  // namespace gransph::io
