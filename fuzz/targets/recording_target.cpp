// Fuzz target of the CSV recording reader: the bytes are a recording file, read as each of the
// four row types (only the one whose header matches gets past the header).
#include <unistd.h>

#include <cstdio>
#include <string>
#include <vector>

#include "fuzz_targets.hpp"
#include "legwheel/recording.hpp"

namespace legwheel::fuzz {
namespace {

template <class T>
void Read(const std::string& path) {
  std::vector<std::string> warnings;
  try {
    (void)ReadCsv<T>(path, &warnings);
  } catch (const RecordingError&) {
  }
}

}  // namespace

int FuzzRecording(const uint8_t* data, size_t size) {
  // ReadCsv reads files: one scratch file per process.
  static const std::string path = "/tmp/legwheel_fuzz_recording_" + std::to_string(getpid());
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return 0;
  const size_t written = std::fwrite(data, 1, size, f);
  std::fclose(f);
  if (written != size) return 0;
  Read<SensorSample>(path);
  Read<GroundTruth>(path);
  Read<MotorCommand>(path);
  Read<ContactEstimate>(path);
  return 0;
}

}  // namespace legwheel::fuzz
