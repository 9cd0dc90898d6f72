// Angle units: radians inside the code, degrees only at the edges (config files, reports,
// command-line flags). The one conversion of the project.
#pragma once

#include <cmath>

namespace legwheel {

/// Degrees to radians. The expression (deg * pi / 180, left to right) is the one the shipped
/// configs were always converted with, so loaded angles stay bit-identical.
constexpr double DegToRad(double deg) { return deg * M_PI / 180.0; }

/// Radians to degrees (reports, messages, the generated config reference).
constexpr double RadToDeg(double rad) { return rad * 180.0 / M_PI; }

}  // namespace legwheel
