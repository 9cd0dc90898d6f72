// estimator.yaml `adaptation:` keys (AdaptationConfig), read and range-checked.
#include "adaptation_config.hpp"

#include <cmath>

namespace legwheel {

const std::vector<std::string>& AdaptationKeys() {
  static const std::vector<std::string> keys = {"adaptation.enabled",
                                                "adaptation.noise_time_constant_s",
                                                "adaptation.noise_dead_band",
                                                "adaptation.noise_max_scale",
                                                "adaptation.threshold_exponent",
                                                "adaptation.schedule_velocity_filter",
                                                "adaptation.mass_time_constant_s",
                                                "adaptation.mass_min_time_s",
                                                "adaptation.mass_dead_band_kg",
                                                "adaptation.mass_max_kg"};
  return keys;
}

AdaptationConfig ReadAdaptationConfig(const ConfigReader& r) {
  AdaptationConfig a;
  a.enabled = r.Bool("adaptation.enabled", a.enabled);
  a.noise_time_constant_s =
      r.Number("adaptation.noise_time_constant_s", 0.01, 100.0, a.noise_time_constant_s);
  a.noise_dead_band = r.Number("adaptation.noise_dead_band", 1.0, 3.0, a.noise_dead_band);
  a.noise_max_scale = r.Number("adaptation.noise_max_scale", 1.0, 10.0, a.noise_max_scale);
  a.threshold_exponent = r.Number("adaptation.threshold_exponent", 0.0, 2.0, a.threshold_exponent);
  a.schedule_velocity_filter =
      r.Bool("adaptation.schedule_velocity_filter", a.schedule_velocity_filter);
  a.mass_time_constant_s =
      r.Number("adaptation.mass_time_constant_s", 0.01, 100.0, a.mass_time_constant_s);
  a.mass_min_time_s = r.Number("adaptation.mass_min_time_s", 0.0, 100.0, a.mass_min_time_s);
  a.mass_dead_band_kg = r.Number("adaptation.mass_dead_band_kg", 0.0, 100.0, a.mass_dead_band_kg);
  a.mass_max_kg = r.Number("adaptation.mass_max_kg", 0.0, 100.0, a.mass_max_kg);
  return a;
}

void ValidateAdaptationConfig(const AdaptationConfig& a,
                              const std::function<void(bool, const std::string&)>& require) {
  require(std::isfinite(a.noise_time_constant_s) && a.noise_time_constant_s > 0.0,
          "adaptation.noise_time_constant_s must be > 0");
  require(a.noise_dead_band >= 1.0, "adaptation.noise_dead_band must be >= 1");
  require(a.noise_max_scale >= 1.0, "adaptation.noise_max_scale must be >= 1");
  require(a.threshold_exponent >= 0.0 && a.threshold_exponent <= 2.0,
          "adaptation.threshold_exponent must be in [0, 2]");
  require(std::isfinite(a.mass_time_constant_s) && a.mass_time_constant_s > 0.0,
          "adaptation.mass_time_constant_s must be > 0");
  require(a.mass_min_time_s >= 0.0 && a.mass_dead_band_kg >= 0.0 && a.mass_max_kg >= 0.0,
          "adaptation.mass_min_time_s, mass_dead_band_kg and mass_max_kg must be >= 0");
}

}  // namespace legwheel
