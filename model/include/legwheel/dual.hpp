// Forward-mode dual numbers with N derivative directions: exact derivatives of closed-form
// code templated on the scalar (the linkage construction d/dtheta, N = 1; the simplified
// model's energies dT/dq, g = dV/dq and dM/dq, N = 4). Header-only, fixed size, no allocation.
#pragma once

#include <array>
#include <cmath>

namespace legwheel {

/// v + sum_k d[k] eps_k with eps_k eps_l = 0.
template <int N>
struct Dual {
  double v = 0.0;
  std::array<double, N> d{};
  Dual() = default;
  Dual(double value) : v(value) {}  // NOLINT: implicit from constants
  /// A variable seeded in direction k.
  static Dual Var(double value, int k) {
    Dual x(value);
    x.d[k] = 1.0;
    return x;
  }
};

template <int N>
inline Dual<N> operator+(const Dual<N>& a, const Dual<N>& b) {
  Dual<N> r(a.v + b.v);
  for (int k = 0; k < N; ++k) r.d[k] = a.d[k] + b.d[k];
  return r;
}
template <int N>
inline Dual<N> operator-(const Dual<N>& a, const Dual<N>& b) {
  Dual<N> r(a.v - b.v);
  for (int k = 0; k < N; ++k) r.d[k] = a.d[k] - b.d[k];
  return r;
}
template <int N>
inline Dual<N> operator-(const Dual<N>& a) {
  Dual<N> r(-a.v);
  for (int k = 0; k < N; ++k) r.d[k] = -a.d[k];
  return r;
}
template <int N>
inline Dual<N> operator*(const Dual<N>& a, const Dual<N>& b) {
  Dual<N> r(a.v * b.v);
  for (int k = 0; k < N; ++k) r.d[k] = a.d[k] * b.v + a.v * b.d[k];
  return r;
}
template <int N>
inline Dual<N> operator*(double a, const Dual<N>& b) {
  Dual<N> r(a * b.v);
  for (int k = 0; k < N; ++k) r.d[k] = a * b.d[k];
  return r;
}
template <int N>
inline Dual<N> operator*(const Dual<N>& b, double a) {
  return a * b;
}
template <int N>
inline Dual<N> operator+(const Dual<N>& a, double b) {
  Dual<N> r = a;
  r.v += b;
  return r;
}
template <int N>
inline Dual<N> operator+(double b, const Dual<N>& a) {
  return a + b;
}
template <int N>
inline Dual<N> operator-(const Dual<N>& a, double b) {
  Dual<N> r = a;
  r.v -= b;
  return r;
}
template <int N>
inline Dual<N> operator-(double b, const Dual<N>& a) {
  return (-a) + b;
}
template <int N>
inline Dual<N>& operator+=(Dual<N>& a, const Dual<N>& b) {
  a = a + b;
  return a;
}
template <int N>
inline Dual<N> sin(const Dual<N>& a) {
  Dual<N> r(std::sin(a.v));
  const double c = std::cos(a.v);
  for (int k = 0; k < N; ++k) r.d[k] = c * a.d[k];
  return r;
}
template <int N>
inline Dual<N> cos(const Dual<N>& a) {
  Dual<N> r(std::cos(a.v));
  const double s = -std::sin(a.v);
  for (int k = 0; k < N; ++k) r.d[k] = s * a.d[k];
  return r;
}

template <int N>
inline Dual<N> operator/(const Dual<N>& a, const Dual<N>& b) {
  Dual<N> r(a.v / b.v);
  const double inv2 = 1.0 / (b.v * b.v);
  for (int k = 0; k < N; ++k) r.d[k] = (a.d[k] * b.v - a.v * b.d[k]) * inv2;
  return r;
}
template <int N>
inline Dual<N> operator/(const Dual<N>& a, double b) {
  return a * (1.0 / b);
}
/// f(a) with f(a.v) = fv and f'(a.v) = dfv (chain rule on every direction).
template <int N>
inline Dual<N> Chain(const Dual<N>& a, double fv, double dfv) {
  Dual<N> r(fv);
  for (int k = 0; k < N; ++k) r.d[k] = dfv * a.d[k];
  return r;
}
template <int N>
inline Dual<N> sqrt(const Dual<N>& a) {
  const double s = std::sqrt(a.v);
  return Chain(a, s, 0.5 / s);
}
template <int N>
inline Dual<N> asin(const Dual<N>& a) {
  return Chain(a, std::asin(a.v), 1.0 / std::sqrt(1.0 - a.v * a.v));
}
template <int N>
inline Dual<N> acos(const Dual<N>& a) {
  return Chain(a, std::acos(a.v), -1.0 / std::sqrt(1.0 - a.v * a.v));
}
template <int N>
inline Dual<N> abs(const Dual<N>& a) {
  return a.v < 0.0 ? -a : a;
}

/// Value of a double or a dual (for code templated on the scalar).
inline double ValueOf(double x) { return x; }
template <int N>
inline double ValueOf(const Dual<N>& x) {
  return x.v;
}

}  // namespace legwheel
