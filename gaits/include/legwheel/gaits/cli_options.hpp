// Command-line flags for GaitOptions (header-only, CLI11), so every tool that runs a gait
// offers the same overrides: --speed, --stand-height, --swing-height, --stair-height,
// --stair-depth, --stair-start-x (SI units) and --gait-dir (folder of gait files).
// Every value is range-checked at parse time against its config key's range (NaN and inf
// refused), and
// CheckGaitOptionsApply() refuses a flag the scenario does not use.
#pragma once

#include <CLI/CLI.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "legwheel/cli_checks.hpp"
#include "legwheel/config_schema.hpp"
#include "legwheel/gaits/command_source.hpp"
#include "legwheel/gaits/gait.hpp"

namespace legwheel::gaits {

/// A CLI check of a flag that overrides config key `key`: finite and within the key's range
/// among `fields` (the key's visit function, see config_schema.hpp), so the range is stated once.
inline CLI::Validator KeyRangeCheck(const std::vector<ConfigFieldInfo>& fields, const char* key) {
  const ConfigFieldInfo& f = FindField(fields, key);
  return cli::FiniteRange(f.min, f.max);
}

/// Adds the gait override flags to `app`; parsed values land in *options (unset flags keep NaN,
/// i.e. the gait file's value). Speed and heights take the ranges of the gait file keys
/// (VisitGait); the stair flags change the simulated stair as well, so they take the ranges of
/// the terrain.stairs.* keys among `sim_fields` (the simulator's config fields). A gait then
/// applies its own, narrower ranges when it loads (transform speed, the climb's stair).
/// `options` must outlive the parse.
inline void AddGaitOptions(CLI::App& app, GaitOptions* options,
                           const std::vector<ConfigFieldInfo>& sim_fields) {
  const std::vector<ConfigFieldInfo> gait_fields = DescribeFields(Gait{}, VisitGait);
  app.add_option("--speed", options->speed_mps, "gait forward speed, m/s (default: gait file)")
      ->check(KeyRangeCheck(gait_fields, "motion.speed_mps"));
  app.add_option("--stand-height", options->stand_height_m,
                 "hip height above the ground in stance, m")
      ->check(KeyRangeCheck(gait_fields, "motion.stand_height_m"));
  app.add_option("--swing-height", options->swing_height_m, "toe / rim clearance in swing, m")
      ->check(KeyRangeCheck(gait_fields, "motion.swing_height_m"));
  app.add_option("--stair-height", options->stair_height_m, "stairs: step rise, m")
      ->check(KeyRangeCheck(sim_fields, "terrain.stairs.height"));
  app.add_option("--stair-depth", options->stair_depth_m, "stairs: step run, m")
      ->check(KeyRangeCheck(sim_fields, "terrain.stairs.depth"));
  app.add_option("--stair-start-x", options->stair_start_x_m,
                 "stairs: x of the first riser in the world, m")
      ->check(KeyRangeCheck(sim_fields, "terrain.stairs.start_x"));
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
