// Every fuzz target over its seed corpus (fuzz/corpus/<target>/) and over the inputs that once
// crashed it (fuzz/regressions/<target>/): each must return without a crash (and, in the
// sanitizer build, without a sanitizer report). Runs in the normal and the sanitizer builds.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "targets/fuzz_targets.hpp"

namespace legwheel::fuzz {
namespace {

namespace fs = std::filesystem;
using Target = int (*)(const uint8_t*, size_t);

// Runs `target` over every file under fuzz/<folder>/<name>/; returns how many it ran.
int RunFolder(Target target, const std::string& folder, const std::string& name) {
  const fs::path dir = fs::path(LEGWHEEL_FUZZ_DIR) / folder / name;
  if (!fs::exists(dir)) return 0;
  int n = 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (!fs::is_regular_file(entry.path()) || entry.path().filename() == "README.md") continue;
    std::ifstream in(entry.path(), std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                  std::istreambuf_iterator<char>());
    SCOPED_TRACE(entry.path().string());
    EXPECT_EQ(target(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()), 0);
    ++n;
  }
  return n;
}

void RunTarget(Target target, const std::string& name) {
  EXPECT_GT(RunFolder(target, "corpus", name), 0) << "no seed corpus for " << name;
  RunFolder(target, "regressions", name);
}

TEST(FuzzRegression, RobotConfigCorpusAndCrashInputs) {
  RunTarget(FuzzRobotConfig, "robot_config");
}
TEST(FuzzRegression, SimConfigCorpusAndCrashInputs) { RunTarget(FuzzSimConfig, "sim_config"); }
TEST(FuzzRegression, EstimatorConfigCorpusAndCrashInputs) {
  RunTarget(FuzzEstimatorConfig, "estimator_config");
}
TEST(FuzzRegression, GaitConfigCorpusAndCrashInputs) { RunTarget(FuzzGaitConfig, "gait_config"); }
TEST(FuzzRegression, RecordingCorpusAndCrashInputs) { RunTarget(FuzzRecording, "recording"); }
#ifdef LEGWHEEL_FUZZ_WITH_DDS
TEST(FuzzRegression, DdsSampleCorpusAndCrashInputs) { RunTarget(FuzzDdsSample, "dds_sample"); }
#endif

}  // namespace
}  // namespace legwheel::fuzz
