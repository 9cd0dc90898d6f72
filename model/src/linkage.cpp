#include "legwheel/linkage.hpp"

#include <cmath>

#include "complex.hpp"
#include "legwheel/dual.hpp"

namespace legwheel {
namespace {

using detail::Cx;
using D1 = Dual<1>;  // d/dtheta

template <class S>
struct SideCx {
  Cx<S> A, B, C, D, E, F, G, H, U, L;
};

// Side R ("+") points in the construction frame (leg axis along -x), leg_geometry.md.
template <class S>
SideCx<S> ConstructSideR(const LinkageGeometry& g, S theta) {
  using detail::Polar;
  using std::abs;
  using std::acos;
  using std::asin;
  using std::cos;
  SideCx<S> p;
  p.A = Polar(theta) * g.l1;
  p.B = Polar(theta) * g.R;
  const S oea = asin(abs(p.A.im) / S(g.l_AE));
  p.E = {p.A.re - cos(oea) * g.l_AE, S(0.0)};
  p.D = p.E + Polar(oea) * g.l6;
  const Cx<S> db = p.D - p.B;
  const S n_db = detail::Norm(db);
  const S dbc = acos((n_db * n_db + S(g.l3 * g.l3 - g.l4 * g.l4)) / (S(2.0 * g.l3) * n_db));
  p.C = p.B + db * Polar(-dbc) * (S(g.l3) / n_db);
  p.F = p.C + (p.B - p.C) * Polar(S(-g.angle_BCF)) * (g.l7 / g.l3);
  const S ogf = asin(abs(p.F.im) / S(g.l8));
  p.G = {p.F.re - cos(ogf) * g.l8, S(0.0)};
  p.U = p.B + (p.C - p.B) * Polar(S(g.angle_UBC)) * (g.R / g.l3);
  p.L = p.F + (p.G - p.F) * Polar(S(g.angle_LFG)) * (g.R / g.l8);
  p.H = p.U + (p.B - p.U) * Polar(S(-g.theta0));
  return p;
}

// Final rotation e^{i(beta + pi/2)}; side L is the complex conjugate of side R before it.
template <class S, class Fn>
void ForEachPoint(SideCx<S>& s, Fn&& fn) {
  for (Cx<S>* c : {&s.A, &s.B, &s.C, &s.D, &s.E, &s.F, &s.G, &s.H, &s.U, &s.L}) fn(*c);
}

void StoreSide(const SideCx<double>& c, SidePoints& out) {
  auto v = [](const Cx<double>& z) { return Vec2(z.re, z.im); };
  out = {v(c.A), v(c.B), v(c.C), v(c.D), v(c.E), v(c.F), v(c.G), v(c.H), v(c.U), v(c.L)};
}

}  // namespace

LegPoints ComputeLegPoints(const LinkageGeometry& g, double theta_rad, double beta_rad) {
  const SideCx<double> r = ConstructSideR<double>(g, theta_rad);
  const Cx<double> rot = detail::Polar(beta_rad + M_PI / 2.0);
  LegPoints out;
  SideCx<double> sr = r, sl = r;
  ForEachPoint(sl, [](Cx<double>& z) { z = detail::Conj(z); });
  ForEachPoint(sr, [&](Cx<double>& z) { z = z * rot; });
  ForEachPoint(sl, [&](Cx<double>& z) { z = z * rot; });
  StoreSide(sr, out.side[0]);
  StoreSide(sl, out.side[1]);
  return out;
}

LegPointsRate ComputeLegPointsRate(const LinkageGeometry& g, double theta_rad) {
  SideCx<D1> r = ConstructSideR<D1>(g, D1::Var(theta_rad, 0));
  // Rotation by +pi/2 at beta = 0: (re, im) -> (-im, re).
  LegPointsRate out;
  for (int s = 0; s < 2; ++s) {
    SideCx<D1> side = r;
    if (s == 1) ForEachPoint(side, [](Cx<D1>& z) { z = detail::Conj(z); });
    SideCx<double> val, der;
    const Cx<D1>* src[] = {&side.A, &side.B, &side.C, &side.D, &side.E,
                           &side.F, &side.G, &side.H, &side.U, &side.L};
    Cx<double>* dv[] = {&val.A, &val.B, &val.C, &val.D, &val.E,
                        &val.F, &val.G, &val.H, &val.U, &val.L};
    Cx<double>* dd[] = {&der.A, &der.B, &der.C, &der.D, &der.E,
                        &der.F, &der.G, &der.H, &der.U, &der.L};
    for (int k = 0; k < 10; ++k) {
      *dv[k] = {-src[k]->im.v, src[k]->re.v};
      *dd[k] = {-src[k]->im.d[0], src[k]->re.d[0]};
    }
    StoreSide(val, out.p.side[s]);
    StoreSide(der, out.dp_dtheta.side[s]);
  }
  return out;
}

}  // namespace legwheel
