// Internal: a 2-D complex type over any scalar (double or legwheel::Dual), so the closed-form
// linkage construction yields exact derivatives d/dtheta.
#pragma once

#include <cmath>

namespace legwheel::detail {

/// Complex number over scalar S: re = x, im = z of the leg plane.
template <class S>
struct Cx {
  S re{}, im{};
};
template <class S>
Cx<S> operator+(Cx<S> a, Cx<S> b) {
  return {a.re + b.re, a.im + b.im};
}
template <class S>
Cx<S> operator-(Cx<S> a, Cx<S> b) {
  return {a.re - b.re, a.im - b.im};
}
template <class S>
Cx<S> operator*(Cx<S> a, Cx<S> b) {
  return {a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re};
}
template <class S, class K>
Cx<S> operator*(Cx<S> a, K k) {
  return {a.re * k, a.im * k};
}
template <class S>
Cx<S> Polar(S angle) {
  using std::cos;
  using std::sin;
  return {cos(angle), sin(angle)};
}
template <class S>
S Norm(Cx<S> a) {
  using std::sqrt;
  return sqrt(a.re * a.re + a.im * a.im);
}
template <class S>
Cx<S> Conj(Cx<S> a) {
  return {a.re, -a.im};
}

}  // namespace legwheel::detail
