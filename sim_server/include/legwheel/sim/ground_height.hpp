// The height of the simulated ground: level, a slope, or the seeded rough heightfield of
// terrain.rough (the grid Bullet collides with is made here, from the run's seed). The run
// summary measures body height above it (falls), the tests check rims against it. Stairs and
// obstacles are not included (their pieces are in terrain.cpp; the summary treats stairs itself).
#pragma once

#include <cstdint>
#include <vector>

#include "legwheel/sim/sim_config.hpp"

namespace legwheel::sim {

class GroundHeight {
 public:
  /// Builds the heightfield (terrain.rough.rms_m > 0) from `seed`: Gaussian white noise on the
  /// grid, smoothed by a Gaussian kernel of standard deviation correlation_m / 2 (so the heights'
  /// correlation is exp(-d^2 / correlation_m^2)), mean 0 and RMS rms_m over the fully rough part,
  /// faded in from flat_until_x_m over blend_m (smoothstep). Same config and seed, same heights.
  GroundHeight(const TerrainConfig& terrain, uint64_t seed);

  /// Ground height at (x_W, y_W), m: tan(slope) x on a slope; on rough ground bilinear between
  /// the grid's heights (Bullet's two triangles per cell differ by < 0.1 mm at the shipped
  /// grid), 0 outside the grid. No allocation.
  double At(double x_W, double y_W) const;

  bool rough() const { return !heights_.empty(); }
  /// The grid (rough only): nx() points along x from x0(), ny() along y from y0(), spacing
  /// grid(), heights()[j * nx() + i] at (x0 + i grid, y0 + j grid), m.
  int nx() const { return nx_; }
  int ny() const { return ny_; }
  double x0() const { return x0_; }
  double y0() const { return y0_; }
  double grid() const { return grid_; }
  const std::vector<double>& heights() const { return heights_; }

 private:
  double tan_slope_ = 0.0;
  int nx_ = 0, ny_ = 0;
  double x0_ = 0.0, y0_ = 0.0, grid_ = 1.0;
  std::vector<double> heights_;
};

}  // namespace legwheel::sim
