// Command-line flags for GaitOptions (header-only, CLI11), so every tool that runs a gait
// offers the same overrides: --speed, --stand-height, --swing-height, --stair-height,
// --stair-depth, --stair-start-x (SI units) and --gait-dir (folder of gait files).
#pragma once

#include <CLI/CLI.hpp>

#include "legwheel/gaits/command_source.hpp"

namespace legwheel::gaits {

/// Adds the gait override flags to `app`; parsed values land in *options (unset flags keep NaN,
/// i.e. the gait file's value). `options` must outlive the parse.
inline void AddGaitOptions(CLI::App& app, GaitOptions* options) {
  app.add_option("--speed", options->speed_mps, "gait forward speed, m/s (default: gait file)");
  app.add_option("--stand-height", options->stand_height_m,
                 "hip height above the ground in stance, m");
  app.add_option("--swing-height", options->swing_height_m, "toe / rim clearance in swing, m");
  app.add_option("--stair-height", options->stair_height_m, "climb: step rise, m");
  app.add_option("--stair-depth", options->stair_depth_m, "climb: step run, m");
  app.add_option("--stair-start-x", options->stair_start_x_m,
                 "climb: x of the first riser in the world, m");
  app.add_option("--gait-dir", options->gait_dir,
                 "folder of gait files (default: $LEGWHEEL_GAIT_DIR or gaits/data)");
}

}  // namespace legwheel::gaits
