// Internal: a forward-mode dual number (value, derivative) and a 2-D complex type over any
// scalar, so the closed-form linkage construction yields exact derivatives d/dtheta.
#pragma once

#include <cmath>

namespace legwheel::detail {

struct Dual {
  double v = 0.0;  ///< value
  double d = 0.0;  ///< derivative with respect to the seeded variable
  Dual() = default;
  Dual(double value, double deriv = 0.0) : v(value), d(deriv) {}
};
inline Dual operator+(Dual a, Dual b) { return {a.v + b.v, a.d + b.d}; }
inline Dual operator-(Dual a, Dual b) { return {a.v - b.v, a.d - b.d}; }
inline Dual operator-(Dual a) { return {-a.v, -a.d}; }
inline Dual operator*(Dual a, Dual b) { return {a.v * b.v, a.d * b.v + a.v * b.d}; }
inline Dual operator/(Dual a, Dual b) { return {a.v / b.v, (a.d * b.v - a.v * b.d) / (b.v * b.v)}; }
inline Dual sin(Dual a) { return {std::sin(a.v), std::cos(a.v) * a.d}; }
inline Dual cos(Dual a) { return {std::cos(a.v), -std::sin(a.v) * a.d}; }
inline Dual sqrt(Dual a) {
  const double s = std::sqrt(a.v);
  return {s, a.d / (2.0 * s)};
}
inline Dual asin(Dual a) { return {std::asin(a.v), a.d / std::sqrt(1.0 - a.v * a.v)}; }
inline Dual acos(Dual a) { return {std::acos(a.v), -a.d / std::sqrt(1.0 - a.v * a.v)}; }
inline Dual abs(Dual a) { return a.v < 0 ? -a : a; }
inline double Value(Dual a) { return a.v; }
inline double Deriv(Dual a) { return a.d; }
inline double Value(double a) { return a; }
inline double Deriv(double) { return 0.0; }

/// Complex number over scalar S: re = x, im = z of the leg plane.
template <class S>
struct Cx {
  S re{}, im{};
};
template <class S> Cx<S> operator+(Cx<S> a, Cx<S> b) { return {a.re + b.re, a.im + b.im}; }
template <class S> Cx<S> operator-(Cx<S> a, Cx<S> b) { return {a.re - b.re, a.im - b.im}; }
template <class S> Cx<S> operator*(Cx<S> a, Cx<S> b) {
  return {a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re};
}
template <class S, class K> Cx<S> operator*(Cx<S> a, K k) { return {a.re * k, a.im * k}; }
template <class S> Cx<S> Polar(S angle) {
  using std::cos;
  using std::sin;
  return {cos(angle), sin(angle)};
}
template <class S> S Norm(Cx<S> a) {
  using std::sqrt;
  return sqrt(a.re * a.re + a.im * a.im);
}
template <class S> Cx<S> Conj(Cx<S> a) { return {a.re, -a.im}; }

}  // namespace legwheel::detail
