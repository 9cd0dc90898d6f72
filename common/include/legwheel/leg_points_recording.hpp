// The simulated joint points of every leg, recorded beside the other CSVs so viewers (the MCAP
// export, the replay page) draw the robot the simulator computed instead of a second copy of the
// kinematics. legs.csv: one row per sample, columns seq, stamp_s, then <leg>_<side>_<point>_<x|z>
// (legs LF RF RH LH, sides R L, points A B C D E F G H U L), hip frame {H}, m. scene.json: what a
// viewer needs to place and join them (hips in {B}, rim and tyre radii, body box, bars, rims;
// "O" in a bar is the hip, the origin (0, 0) of {H}) and the terrain simulated.
#pragma once

#include <array>
#include <cstdint>
#include <cstdio>
#include <string>

#include "legwheel/types.hpp"

namespace legwheel {

constexpr int kNumLegSides = 2;      ///< side R ("+", phi_R) then its mirror L
constexpr int kNumJointPoints = 10;  ///< A B C D E F G H U L per side
constexpr std::array<const char*, kNumJointPoints> kJointPointNames = {"A", "B", "C", "D", "E",
                                                                       "F", "G", "H", "U", "L"};
constexpr const char* kLegsCsv = "legs.csv";
constexpr const char* kSceneJson = "scene.json";

/// Joint points of the four legs at one sample.
struct LegPointsSample {
  uint64_t seq = 0;      ///< seq of the sensor sample taken at the same instant
  double stamp_s = 0.0;  ///< sample time, s
  /// p_H[leg][side][point] = (x, z) of that joint point in the leg's hip frame, m.
  std::array<std::array<std::array<std::array<double, 2>, kNumJointPoints>, kNumLegSides>, kNumLegs>
      p_H{};
};

/// Appends LegPointsSample rows to legs.csv (header on construction). Write() does not allocate
/// (buffered stdio, 1 um resolution). Throws RecordingError if the file cannot be made.
class LegPointsCsvWriter {
 public:
  explicit LegPointsCsvWriter(const std::string& path);
  ~LegPointsCsvWriter();
  LegPointsCsvWriter(const LegPointsCsvWriter&) = delete;
  LegPointsCsvWriter& operator=(const LegPointsCsvWriter&) = delete;
  void Write(const LegPointsSample& row);
  /// Writes the buffered rows to the file. Does not allocate. Throws RecordingError naming the
  /// file when a write failed (now or since the last Flush).
  void Flush();

 private:
  std::FILE* file_ = nullptr;
  std::string path_;
};

/// The simulated terrain: flat ground at z = 0, or `count` steps rising in +x.
struct TerrainInfo {
  bool stairs = false;
  int count = 0;           ///< number of steps
  double height_m = 0.0;   ///< rise of each step, m
  double depth_m = 0.0;    ///< run of each step along x, m
  double start_x_m = 0.0;  ///< x of the first riser in {W}, m
};

/// The fixed facts a viewer needs to draw legs.csv.
struct SceneInfo {
  std::array<std::array<double, 3>, kNumLegs> p_BoH_B{};  ///< hip O_i from the body COM, {B}, m
  double rim_radius_m = 0.0;                              ///< rim pitch radius R, m
  double tyre_radius_m = 0.0;                             ///< tyre thickness r, m
  double rim_width_m = 0.0;                               ///< tyre width along y, m
  std::array<double, 3> body_size_m{};                    ///< body box x, y, z, m
  TerrainInfo terrain;
};

/// Writes scene.json: frame, point names, the info above, the bars (point chains of one rigid
/// bar, hip O first where it is on the bar), the rims (centre, from, to: an arc about the
/// centre) and the terrain. Throws RecordingError if the file cannot be written.
void WriteSceneJson(const std::string& path, const SceneInfo& info);

}  // namespace legwheel
