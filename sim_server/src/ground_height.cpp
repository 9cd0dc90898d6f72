// The ground's height: slope and the seeded rough heightfield (see ground_height.hpp).
#include "legwheel/sim/ground_height.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace legwheel::sim {
namespace {

// A stream of its own for the heights (the sensor noise draws from the seed as it is).
uint64_t HeightSeed(uint64_t seed) {
  uint64_t z = seed + 0x9e3779b97f4a7c15ULL * 0x5eed7e11ULL;  // SplitMix64 of a shifted seed
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// Normalised Gaussian kernel of standard deviation sigma_cells, half width 3 sigma.
std::vector<double> Kernel(double sigma_cells) {
  const int half = std::max(1, static_cast<int>(std::ceil(3.0 * sigma_cells)));
  std::vector<double> k(2 * half + 1);
  double sum = 0.0;
  for (int i = -half; i <= half; ++i) {
    k[i + half] = std::exp(-0.5 * i * i / (sigma_cells * sigma_cells));
    sum += k[i + half];
  }
  for (double& v : k) v /= sum;
  return k;
}

double SmoothStep(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * (3.0 - 2.0 * u);
}

}  // namespace

GroundHeight::GroundHeight(const TerrainConfig& terrain, uint64_t seed)
    : tan_slope_(std::tan(terrain.slope_rad)) {
  const RoughConfig& r = terrain.rough;
  if (r.rms_m <= 0.0) return;
  grid_ = r.grid_m;
  nx_ = static_cast<int>(std::floor((r.x_max_m - r.x_min_m) / grid_)) + 1;
  ny_ = 2 * static_cast<int>(std::floor(r.half_width_m / grid_)) + 1;
  x0_ = r.x_min_m;
  y0_ = -0.5 * (ny_ - 1) * grid_;
  // White noise on a grid padded by the kernel's half width (no fall-off at the edges), then
  // the separable smoothing along x and along y.
  const std::vector<double> k = Kernel(0.5 * r.correlation_m / grid_);
  const int half = static_cast<int>(k.size() / 2);
  const int px = nx_ + 2 * half, py = ny_ + 2 * half;
  std::mt19937_64 rng(HeightSeed(seed));
  std::normal_distribution<double> unit(0.0, 1.0);
  std::vector<double> white(static_cast<size_t>(px) * py);
  for (double& v : white) v = unit(rng);
  std::vector<double> along_x(static_cast<size_t>(nx_) * py, 0.0);
  for (int j = 0; j < py; ++j) {
    for (int i = 0; i < nx_; ++i) {
      double s = 0.0;
      for (int m = 0; m < static_cast<int>(k.size()); ++m) s += k[m] * white[j * px + i + m];
      along_x[j * nx_ + i] = s;
    }
  }
  heights_.assign(static_cast<size_t>(nx_) * ny_, 0.0);
  for (int j = 0; j < ny_; ++j) {
    for (int i = 0; i < nx_; ++i) {
      double s = 0.0;
      for (int m = 0; m < static_cast<int>(k.size()); ++m) s += k[m] * along_x[(j + m) * nx_ + i];
      heights_[j * nx_ + i] = s;
    }
  }
  // Mean 0 and RMS rms_m over the fully rough part, then the fade-in from the flat spawn area.
  const double x_full = r.flat_until_x_m + r.blend_m;
  double sum = 0.0, sum2 = 0.0;
  long n = 0;
  for (int j = 0; j < ny_; ++j) {
    for (int i = 0; i < nx_; ++i) {
      if (x0_ + i * grid_ < x_full) continue;
      sum += heights_[j * nx_ + i];
      ++n;
    }
  }
  const double mean = n > 0 ? sum / n : 0.0;
  for (int j = 0; j < ny_; ++j) {
    for (int i = 0; i < nx_; ++i) {
      if (x0_ + i * grid_ < x_full) continue;
      const double d = heights_[j * nx_ + i] - mean;
      sum2 += d * d;
    }
  }
  const double scale = n > 0 && sum2 > 0.0 ? r.rms_m / std::sqrt(sum2 / n) : 0.0;
  for (int j = 0; j < ny_; ++j) {
    for (int i = 0; i < nx_; ++i) {
      const double x = x0_ + i * grid_;
      const double fade =
          r.blend_m > 0.0 ? SmoothStep((x - r.flat_until_x_m) / r.blend_m) : (x >= x_full);
      heights_[j * nx_ + i] = fade * scale * (heights_[j * nx_ + i] - mean);
    }
  }
}

double GroundHeight::At(double x_W, double y_W) const {
  if (heights_.empty()) return tan_slope_ * x_W;
  const double u = (x_W - x0_) / grid_, v = (y_W - y0_) / grid_;
  if (u < 0.0 || v < 0.0 || u > nx_ - 1 || v > ny_ - 1) return 0.0;
  const int i = std::min(static_cast<int>(u), nx_ - 2), j = std::min(static_cast<int>(v), ny_ - 2);
  const double a = u - i, b = v - j;
  const double* h = heights_.data();
  return (1 - a) * (1 - b) * h[j * nx_ + i] + a * (1 - b) * h[j * nx_ + i + 1] +
         (1 - a) * b * h[(j + 1) * nx_ + i] + a * b * h[(j + 1) * nx_ + i + 1];
}

}  // namespace legwheel::sim
