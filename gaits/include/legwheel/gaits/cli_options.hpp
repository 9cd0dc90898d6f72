// Command-line flags for GaitOptions (header-only, CLI11), so every tool that runs a gait
// offers the same overrides: --speed, --stand-height, --swing-height, --stair-height,
// --stair-depth, --stair-start-x (SI units) and --gait-dir (folder of gait files).
// Every value is range-checked at parse time (NaN and inf refused), and
// CheckGaitOptionsApply() refuses a flag the scenario does not use.
#pragma once

#include <CLI/CLI.hpp>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "legwheel/cli_checks.hpp"
#include "legwheel/gaits/command_source.hpp"

namespace legwheel::gaits {

/// Allowed range of one numeric gait flag.
struct GaitFlagRange {
  const char* flag;  ///< e.g. "--speed"
  const char* key;   ///< the file key whose range it takes
  double lo, hi;
};

/// The ranges of the gait flags, defined once. Speed and heights: the gait files' ranges
/// (gaits/src/gait.cpp, ValidateGait). Stair flags change the simulated stair as well, so they
/// take sim.yaml's terrain.stairs ranges (sim_server/src/sim_config.cpp); the climb gait then
/// applies its own, narrower ones (stair_height_m 0.02-0.2, stair_depth_m 0.2-1.0,
/// stair_start_x_m 0.4-5.0) when it plans on that stair.
inline constexpr std::array<GaitFlagRange, 6> kGaitFlagRanges = {{
    {"--speed", "motion.speed_mps", 0.0, 1.5},
    {"--stand-height", "motion.stand_height_m", 0.1, 0.36},
    {"--swing-height", "motion.swing_height_m", 0.005, 0.25},
    {"--stair-height", "terrain.stairs.height", 0.01, 0.5},
    {"--stair-depth", "terrain.stairs.depth", 0.05, 5.0},
    {"--stair-start-x", "terrain.stairs.start_x", -10.0, 10.0},
}};

/// The range of `flag` from kGaitFlagRanges.
inline CLI::Validator GaitFlagCheck(const char* flag) {
  for (const GaitFlagRange& r : kGaitFlagRanges) {
    if (std::string(r.flag) == flag) return cli::FiniteRange(r.lo, r.hi);
  }
  throw std::logic_error(std::string("no range for gait flag ") + flag);
}

/// Adds the gait override flags to `app`; parsed values land in *options (unset flags keep NaN,
/// i.e. the gait file's value). `options` must outlive the parse.
inline void AddGaitOptions(CLI::App& app, GaitOptions* options) {
  app.add_option("--speed", options->speed_mps, "gait forward speed, m/s (default: gait file)")
      ->check(GaitFlagCheck("--speed"));
  app.add_option("--stand-height", options->stand_height_m,
                 "hip height above the ground in stance, m")
      ->check(GaitFlagCheck("--stand-height"));
  app.add_option("--swing-height", options->swing_height_m, "toe / rim clearance in swing, m")
      ->check(GaitFlagCheck("--swing-height"));
  app.add_option("--stair-height", options->stair_height_m, "stairs: step rise, m")
      ->check(GaitFlagCheck("--stair-height"));
  app.add_option("--stair-depth", options->stair_depth_m, "stairs: step run, m")
      ->check(GaitFlagCheck("--stair-depth"));
  app.add_option("--stair-start-x", options->stair_start_x_m,
                 "stairs: x of the first riser in the world, m")
      ->check(GaitFlagCheck("--stair-start-x"));
  app.add_option("--gait-dir", options->gait_dir,
                 "folder of gait files (default: $LEGWHEEL_GAIT_DIR or gaits/data)");
}

/// Empty when every gait flag that was given applies to `scenario` (with a stair in the world
/// when `stairs_terrain`); otherwise a message naming the first flag that does not and why.
/// stand holds a fixed pose (no gait flag applies); wheel rolls on its rims (no stance or
/// swing height); the stair flags need a stair (the climb, or --terrain stairs).
inline std::string CheckGaitOptionsApply(const std::string& scenario, const GaitOptions& o,
                                         bool stairs_terrain) {
  auto given = [](double v) { return !std::isnan(v); };
  auto refuse = [&](const char* flag, const std::string& why) {
    return std::string(flag) + " does not apply to --scenario " + scenario + ": " + why;
  };
  if (scenario == "stand") {
    const char* why = "stand holds a fixed pose";
    if (given(o.speed_mps)) return refuse("--speed", why);
    if (given(o.stand_height_m)) return refuse("--stand-height", why);
    if (given(o.swing_height_m)) return refuse("--swing-height", why);
    if (!o.gait_dir.empty()) return refuse("--gait-dir", why);
  }
  if (scenario == "wheel" || scenario == "wheel_obstacles" || scenario == "wheel_lift") {
    const char* why = "wheel mode rolls on the rims (no stance or swing height)";
    if (given(o.stand_height_m)) return refuse("--stand-height", why);
    if (given(o.swing_height_m)) return refuse("--swing-height", why);
  }
  if (!stairs_terrain) {
    const char* why = "there is no stair (use --scenario climb or --terrain stairs)";
    if (given(o.stair_height_m)) return refuse("--stair-height", why);
    if (given(o.stair_depth_m)) return refuse("--stair-depth", why);
    if (given(o.stair_start_x_m)) return refuse("--stair-start-x", why);
  }
  return std::string();
}

}  // namespace legwheel::gaits
