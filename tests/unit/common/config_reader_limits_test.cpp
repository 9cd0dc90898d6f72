// What the config reader refuses (each with the file name and a clear reason) and how it scales.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>

#include "legwheel/config_reader.hpp"

namespace legwheel {
namespace {

// The ConfigError message of parsing `yaml` as "test.yaml", or "" if it parsed.
std::string ParseError(const std::string& yaml) {
  try {
    ConfigReader::FromString(yaml, "test.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Nested map aliases: level k is a map of `fan` aliases to level k-1, so the expanded document
// has fan^levels leaves while the text stays a few kilobytes.
std::string AliasBomb(int levels, int fan) {
  std::string yaml = "l0: &l0 {x: 1}\n";
  for (int k = 1; k <= levels; ++k) {
    yaml += "l" + std::to_string(k) + ": &l" + std::to_string(k) + " {";
    for (int i = 0; i < fan; ++i) {
      yaml +=
          (i ? ", " : "") + std::string("k") + std::to_string(i) + ": *l" + std::to_string(k - 1);
    }
    yaml += "}\n";
  }
  return yaml;
}

TEST(ConfigReaderRefuses, FlowSequenceKeyNamingFileAndLine) {
  const std::string msg = ParseError("a: 1\n[a, b]: 1\n");
  EXPECT_TRUE(Contains(msg, "test.yaml")) << msg;
  EXPECT_TRUE(Contains(msg, "line 2")) << msg;
  EXPECT_TRUE(Contains(msg, "complex keys")) << msg;
}

TEST(ConfigReaderRefuses, ExplicitMapKey) {
  const std::string msg = ParseError("motor:\n  ? speed_limit_radps: 30.0\n");
  EXPECT_TRUE(Contains(msg, "test.yaml")) << msg;
  EXPECT_TRUE(Contains(msg, "complex keys")) << msg;
  EXPECT_TRUE(Contains(msg, "'motor'")) << msg;
}

TEST(ConfigReaderRefuses, DuplicateKeyNamingBothLines) {
  const std::string msg = ParseError("body:\n  mass: 19\n  size: 1\n  mass: 500\n");
  EXPECT_TRUE(Contains(msg, "duplicate key 'mass'")) << msg;
  EXPECT_TRUE(Contains(msg, "line 4")) << msg;
  EXPECT_TRUE(Contains(msg, "first at line 2")) << msg;
}

TEST(ConfigReaderRefuses, DottedKey) {
  const std::string msg = ParseError("body:\n  mass: 19\nbody.mass: 500\n");
  EXPECT_TRUE(Contains(msg, "'body.mass'")) << msg;
  EXPECT_TRUE(Contains(msg, "contains '.'")) << msg;
}

TEST(ConfigReaderRefuses, AliasBombWithinOneSecond) {
  const std::string yaml = AliasBomb(9, 9);  // 9^9 = 387 million leaves in 1.8 kB
  ASSERT_LT(yaml.size(), 2500u);
  const auto t0 = std::chrono::steady_clock::now();
  const std::string msg = ParseError(yaml);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(Contains(msg, "expands to more than")) << msg;
  EXPECT_TRUE(Contains(msg, "test.yaml")) << msg;
  EXPECT_LT(s, 1.0);
}

TEST(ConfigReaderRefuses, RecursiveAlias) {
  const std::string msg = ParseError("a: &x\n  b: *x\n");
  EXPECT_TRUE(Contains(msg, "contains it")) << msg;
}

TEST(ConfigReaderRefuses, DirectoryPath) {
  try {
    ConfigReader::FromFile(LEGWHEEL_TEST_CONFIG_DIR);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(Contains(e.what(), LEGWHEEL_TEST_CONFIG_DIR)) << e.what();
    EXPECT_TRUE(Contains(e.what(), "is a directory")) << e.what();
  }
}

TEST(ConfigReaderRefuses, UnreadableFile) {
  if (geteuid() == 0) GTEST_SKIP() << "root reads every file";
  const std::string path = ::testing::TempDir() + "/unreadable_config.yaml";
  std::ofstream(path) << "a: 1\n";
  ASSERT_EQ(chmod(path.c_str(), 0), 0);
  try {
    ConfigReader::FromFile(path);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(Contains(e.what(), path)) << e.what();
    EXPECT_TRUE(Contains(e.what(), "cannot open")) << e.what();
  }
  std::remove(path.c_str());
}

TEST(ConfigReaderRefuses, SyntaxErrorNamingFileAndLine) {
  const std::string msg = ParseError("a: 1\nb: [1, 2\n");
  EXPECT_TRUE(Contains(msg, "test.yaml: YAML parse error at line")) << msg;
}

TEST(ConfigReader, AliasesWithinTheBudgetAreRead) {
  const ConfigReader r =
      ConfigReader::FromString("base: &b\n  x: 2.5\ncopy: *b\nlist: [&v 1.5, *v]\n", "t.yaml");
  EXPECT_EQ(r.Number("copy.x", 0.0, 10.0), 2.5);
  EXPECT_EQ(r.Numbers("list", 2, 0.0, 10.0), (std::vector<double>{1.5, 1.5}));
}

TEST(ConfigReader, SixteenMegabyteConfigLoadsWithinSixtySeconds) {
  std::string yaml;
  yaml.reserve(17u << 20);
  int sections = 0, keys_per_section = 1000;
  while (yaml.size() < (16u << 20)) {
    yaml += "section" + std::to_string(sections++) + ":\n";
    for (int k = 0; k < keys_per_section; ++k) {
      yaml += "  key" + std::to_string(k) + ": " + std::to_string(k) + ".25\n";
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  const ConfigReader r = ConfigReader::FromString(yaml, "big.yaml");
  double sum = 0.0;
  for (int s = 0; s < sections; ++s) {
    sum += r.Number("section" + std::to_string(s) + ".key999", 0.0, 1e4);
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(sum, 999.25 * sections);
  EXPECT_LT(secs, 60.0);
  std::printf("16 MB config (%d sections x %d keys): parsed and read in %.2f s\n", sections,
              keys_per_section, secs);
}

}  // namespace
}  // namespace legwheel
