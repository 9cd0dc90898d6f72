// The rim points of a whole candidate grid at once (internal to legwheel_estimator).
#pragma once

#include "legwheel/rim.hpp"

namespace legwheel {

/// EvaluateRimPoint for every candidate of `grid` (same formulas, trigonometry shared along
/// each segment's lattice by angle addition). out: grid.size points. No allocation.
void GridRimPoints(const RimGeometry& geom, const RimGrid& grid, double beta_rad, double step_rad,
                   RimPoint* out);

}  // namespace legwheel
