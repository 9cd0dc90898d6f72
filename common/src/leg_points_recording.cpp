#include "legwheel/leg_points_recording.hpp"

#include <cerrno>
#include <cstring>

#include "legwheel/recording.hpp"

namespace legwheel {
namespace {

constexpr std::array<const char*, kNumLegSides> kSideNames = {"R", "L"};

std::FILE* OpenOrThrow(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw RecordingError(path + ": cannot open for writing: " + std::strerror(errno));
  return f;
}

}  // namespace

LegPointsCsvWriter::LegPointsCsvWriter(const std::string& path)
    : file_(OpenOrThrow(path)), path_(path) {
  std::setvbuf(file_, nullptr, _IOFBF, 1 << 16);
  std::fputs("seq,stamp_s", file_);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    for (int side = 0; side < kNumLegSides; ++side) {
      for (const char* point : kJointPointNames) {
        for (const char* axis : {"x", "z"}) {
          std::fprintf(file_, ",%s_%s_%s_%s", kLegNames[leg], kSideNames[side], point, axis);
        }
      }
    }
  }
  std::fputc('\n', file_);
}

LegPointsCsvWriter::~LegPointsCsvWriter() { std::fclose(file_); }

void LegPointsCsvWriter::Flush() {
  if (std::fflush(file_) != 0 || std::ferror(file_)) {
    const int err = errno;
    throw RecordingError(path_ + ": write failed: " + (err ? std::strerror(err) : "I/O error"));
  }
}

void LegPointsCsvWriter::Write(const LegPointsSample& row) {
  std::fprintf(file_, "%llu,%.17g", static_cast<unsigned long long>(row.seq), row.stamp_s);
  for (const auto& leg : row.p_H) {
    for (const auto& side : leg) {
      for (const auto& p : side) std::fprintf(file_, ",%.6f,%.6f", p[0], p[1]);
    }
  }
  std::fputc('\n', file_);
}

void WriteSceneJson(const std::string& path, const SceneInfo& info) {
  std::FILE* f = OpenOrThrow(path);
  std::fprintf(
      f, "{\n  \"frame\": \"H\",\n  \"units\": \"m\",\n  \"hip_point\": \"O\",\n  \"legs\": [");
  for (int leg = 0; leg < kNumLegs; ++leg)
    std::fprintf(f, "%s\"%s\"", leg ? ", " : "", kLegNames[leg]);
  std::fprintf(f, "],\n  \"sides\": [\"R\", \"L\"],\n  \"points\": [");
  for (int i = 0; i < kNumJointPoints; ++i) {
    std::fprintf(f, "%s\"%s\"", i ? ", " : "", kJointPointNames[i]);
  }
  std::fprintf(f, "],\n  \"p_BoH_B_m\": [");
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const auto& p = info.p_BoH_B[leg];
    std::fprintf(f, "%s[%.17g, %.17g, %.17g]", leg ? ", " : "", p[0], p[1], p[2]);
  }
  std::fprintf(f,
               "],\n  \"rim_radius_m\": %.17g,\n  \"tyre_radius_m\": %.17g,\n"
               "  \"rim_width_m\": %.17g,\n  \"body_size_m\": [%.17g, %.17g, %.17g],\n",
               info.rim_radius_m, info.tyre_radius_m, info.rim_width_m, info.body_size_m[0],
               info.body_size_m[1], info.body_size_m[2]);
  // Per side: crank O-A-B, bar A-D-E, bar D-C; the rims are arcs (the upper rim also holds the
  // pins B and C on its chord side, drawn as the bar B-C-F).
  std::fprintf(f,
               "  \"bars\": [[\"O\", \"A\", \"B\"], [\"A\", \"D\", \"E\"], [\"D\", \"C\"], "
               "[\"B\", \"C\", \"F\"]],\n"
               "  \"rims\": [{\"name\": \"upper\", \"center\": \"U\", \"from\": \"H\", \"to\": "
               "\"F\"}, {\"name\": \"lower\", \"center\": \"L\", \"from\": \"F\", \"to\": "
               "\"G\"}],\n");
  const TerrainInfo& t = info.terrain;
  std::fprintf(f,
               "  \"terrain\": {\"type\": \"%s\", \"count\": %d, \"height_m\": %.17g, "
               "\"depth_m\": %.17g, \"start_x_m\": %.17g}\n}\n",
               t.stairs ? "stairs" : "flat", t.count, t.height_m, t.depth_m, t.start_x_m);
  const bool ok = std::ferror(f) == 0;
  if (std::fclose(f) != 0 || !ok) throw RecordingError(path + ": write failed");
}

}  // namespace legwheel
