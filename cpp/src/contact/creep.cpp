#include "raildyn/contact/creep.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "raildyn/model/errors.hpp"

namespace raildyn {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Kalker 1990 Table E.3 (as tabulated in CONTACT, m_hertz.f90): rows g = 0.1 ... 1.0, first for
// a/b = g (a <= b), then for b/a = g (a > b); per row C11, C22, C23 at nu = 0, 0.25, 0.5.
struct Row {
  double c11[3], c22[3], c23[3];
};
constexpr Row kAOverB[10] = {
    {{2.51, 3.31, 4.85}, {2.51, 2.52, 2.53}, {0.334, 0.473, 0.731}},
    {{2.59, 3.37, 4.81}, {2.59, 2.63, 2.66}, {0.483, 0.603, 0.809}},
    {{2.68, 3.44, 4.80}, {2.68, 2.75, 2.81}, {0.607, 0.715, 0.889}},
    {{2.78, 3.53, 4.82}, {2.78, 2.88, 2.98}, {0.720, 0.823, 0.977}},
    {{2.88, 3.62, 4.83}, {2.88, 3.01, 3.14}, {0.827, 0.929, 1.070}},
    {{2.98, 3.72, 4.91}, {2.98, 3.14, 3.31}, {0.930, 1.030, 1.180}},
    {{3.09, 3.81, 4.97}, {3.09, 3.28, 3.48}, {1.030, 1.140, 1.290}},
    {{3.19, 3.91, 5.05}, {3.19, 3.41, 3.65}, {1.130, 1.250, 1.400}},
    {{3.29, 4.01, 5.12}, {3.29, 3.54, 3.82}, {1.230, 1.360, 1.510}},
    {{3.40, 4.12, 5.20}, {3.40, 3.67, 3.98}, {1.330, 1.470, 1.630}},
};
constexpr Row kBOverA[10] = {
    {{10.7, 11.7, 12.9}, {10.7, 12.8, 16.0}, {12.2, 14.6, 18.0}},
    {{6.96, 7.78, 8.82}, {6.96, 8.14, 9.79}, {5.72, 6.63, 7.89}},
    {{5.57, 6.34, 7.34}, {5.57, 6.40, 7.51}, {3.79, 4.32, 5.01}},
    {{4.84, 5.57, 6.57}, {4.84, 5.48, 6.31}, {2.88, 3.24, 3.70}},
    {{4.37, 5.10, 6.11}, {4.37, 4.90, 5.56}, {2.35, 2.62, 2.96}},
    {{4.06, 4.78, 5.80}, {4.06, 4.50, 5.04}, {2.01, 2.23, 2.50}},
    {{3.82, 4.54, 5.58}, {3.82, 4.21, 4.67}, {1.76, 1.95, 2.18}},
    {{3.65, 4.36, 5.42}, {3.65, 3.99, 4.39}, {1.58, 1.75, 1.94}},
    {{3.51, 4.22, 5.30}, {3.51, 3.81, 4.16}, {1.44, 1.59, 1.77}},
    {{3.40, 4.12, 5.20}, {3.40, 3.67, 3.98}, {1.33, 1.47, 1.63}},
};

// The parabola in 1/C through nu = 0, 0.25, 0.5, evaluated at nu.
double InNu(const double c[3], double nu) {
  const double y0 = 1.0 / c[0], y1 = 1.0 / c[1], y2 = 1.0 / c[2];
  const double l0 = (nu - 0.25) * (nu - 0.5) / ((0.0 - 0.25) * (0.0 - 0.5));
  const double l1 = (nu - 0.0) * (nu - 0.5) / ((0.25 - 0.0) * (0.25 - 0.5));
  const double l2 = (nu - 0.0) * (nu - 0.25) / ((0.5 - 0.0) * (0.5 - 0.25));
  return 1.0 / (y0 * l0 + y1 * l1 + y2 * l2);
}

[[noreturn]] void Invalid(const std::string& what, const std::string& field, double value, const std::string& expected) {
  throw ModelError(what + ": field '" + field + "' = " + FormatNumber(value) + " is invalid: expected " + expected);
}

double Limit(const ContactPatch& p) { return p.friction * p.normal_force; }

}  // namespace

KalkerCoefficients KalkerLinearCoefficients(double a_over_b, double poisson, bool clamp) {
  if (clamp && std::isfinite(a_over_b) && a_over_b > 0) a_over_b = std::clamp(a_over_b, 0.1, 10.0);
  if (!(a_over_b >= 0.1 - 1e-12 && a_over_b <= 10.0 + 1e-9))
    Invalid("Kalker coefficients", "a_over_b", a_over_b, "0.1 to 10 (the range of Kalker's table)");
  if (!(poisson >= 0.0 && poisson <= 0.5)) Invalid("Kalker coefficients", "poisson", poisson, "0 to 0.5");
  const bool wide = a_over_b <= 1.0;  // a <= b: rows by a/b
  const double g = wide ? a_over_b : 1.0 / a_over_b;
  const Row* rows = wide ? kAOverB : kBOverA;
  const double pos = std::clamp(g * 10.0 - 1.0, 0.0, 9.0);  // rows at g = 0.1, ..., 1.0
  const int i = std::min(8, static_cast<int>(pos));
  const double t = pos - i;
  KalkerCoefficients k;
  k.c11 = (1 - t) * InNu(rows[i].c11, poisson) + t * InNu(rows[i + 1].c11, poisson);
  k.c22 = (1 - t) * InNu(rows[i].c22, poisson) + t * InNu(rows[i + 1].c22, poisson);
  k.c23 = (1 - t) * InNu(rows[i].c23, poisson) + t * InNu(rows[i + 1].c23, poisson);
  return k;
}

void ValidatePatch(const ContactPatch& p) {
  if (!(std::isfinite(p.a) && p.a > 0)) Invalid("contact patch", "a", p.a, "a semi-axis > 0 m");
  if (!(std::isfinite(p.b) && p.b > 0)) Invalid("contact patch", "b", p.b, "a semi-axis > 0 m");
  if (!(std::isfinite(p.normal_force) && p.normal_force >= 0))
    Invalid("contact patch", "normal_force", p.normal_force, "a force >= 0 N");
  if (!(std::isfinite(p.shear_modulus) && p.shear_modulus > 0))
    Invalid("contact patch", "shear_modulus", p.shear_modulus, "a modulus > 0 Pa");
  if (!(std::isfinite(p.friction) && p.friction >= 0)) Invalid("contact patch", "friction", p.friction, "mu >= 0");
}

CreepForce KalkerLinearForce(const ContactPatch& p, const Creepages& c, bool clamp) {
  const KalkerCoefficients k = KalkerLinearCoefficients(p.a / p.b, p.poisson, clamp);
  const double gab = p.shear_modulus * p.a * p.b;
  CreepForce f;
  f.fx = -gab * k.c11 * c.longitudinal;
  f.fy = -gab * k.c22 * c.lateral - p.shear_modulus * std::pow(p.a * p.b, 1.5) * k.c23 * c.spin;
  const double resultant = std::hypot(f.fx, f.fy), limit = Limit(p);
  if (resultant > limit && resultant > 0) {
    f.fx *= limit / resultant;
    f.fy *= limit / resultant;
  }
  return f;
}

CreepForce ShenHedrickElkinsForce(const ContactPatch& p, const Creepages& c, bool clamp) {
  CreepForce lin = KalkerLinearForce(ContactPatch{p.a, p.b, p.normal_force, p.shear_modulus, p.poisson, 1e300}, c, clamp);
  const double resultant = std::hypot(lin.fx, lin.fy), limit = Limit(p);
  if (!(resultant > 0) || !(limit > 0)) return {limit > 0 ? lin.fx : 0.0, limit > 0 ? lin.fy : 0.0, 0.0};
  const double f = resultant / limit;
  const double saturated = f <= 3.0 ? limit * (f - f * f / 3.0 + f * f * f / 27.0) : limit;
  lin.fx *= saturated / resultant;
  lin.fy *= saturated / resultant;
  return lin;
}

CreepForce PolachForce(const ContactPatch& p, const Creepages& c, const CreepOptions& o) {
  const double limit = Limit(p);
  if (!(limit > 0)) return {};
  // the resultant creepage with spin: the lateral one increased by spin a where that increases it
  const double with_spin = c.lateral + c.spin * p.a;
  const double lateral_c = std::abs(with_spin) > std::abs(c.lateral) ? with_spin : c.lateral;
  const double s_c = std::hypot(c.longitudinal, lateral_c);
  if (!(s_c > 0)) return {};
  const KalkerCoefficients k = KalkerLinearCoefficients(p.a / p.b, p.poisson, o.clamp_kalker);
  // creep part: the coefficient C along the direction of (xi, eta) (zero for pure spin, whose
  // creep part has no component), the gradient e along the resultant s_C
  const double s = std::hypot(c.longitudinal, c.lateral);
  const double coefficient =
      s > 0 ? 3.0 * p.shear_modulus / (8.0 * p.a) * std::hypot(k.c11 * c.longitudinal / s, k.c22 * c.lateral / s) : 0.0;
  const double e = 2.0 / 3.0 * coefficient * kPi * p.a * p.a * p.b * s_c / limit;
  const double force = 2.0 * limit / kPi * (o.polach_ka * e / (1.0 + o.polach_ka * o.polach_ka * e * e) +
                                            std::atan(o.polach_ks * e));
  // spin part (Polach 2000): K_M from the spin gradient e_M, K_S the ellipse factor; K_M < 0
  const double k_s = 1.0 + 6.3 * (1.0 - std::exp(-p.a / p.b));
  const double e_m = 8.0 / 3.0 * p.shear_modulus * p.b * std::sqrt(p.a * p.b) * k.c23 * std::abs(lateral_c) /
                     (k_s * limit);
  // with delta = (e_M^2 - 1) / (e_M^2 + 1) and t = 1 - delta = 2 / (e_M^2 + 1):
  // delta^3 / 3 - delta^2 / 2 + 1/6 = t^2 (1/2 - t/3) and 1 - delta^2 = t (2 - t), without cancellation
  const double t = 2.0 / (e_m * e_m + 1.0);
  const double one_minus_d2 = t * (2.0 - t);
  const double k_m = e_m * t * t * (0.5 - t / 3.0) - one_minus_d2 * std::sqrt(one_minus_d2) / 3.0;
  const double spin_force = 9.0 / 16.0 * p.a * limit * k_m * k_s * c.spin / s_c;
  CreepForce f{-force * c.longitudinal / s_c, -force * c.lateral / s_c + spin_force, 0.0};
  const double resultant = std::hypot(f.fx, f.fy);
  if (resultant > limit) {  // the spin part can push the sum past Coulomb's limit: scale back
    f.fx *= limit / resultant;
    f.fy *= limit / resultant;
  }
  return f;
}

CreepForce FastsimForce(const ContactPatch& p, const Creepages& c, const CreepOptions& o) {
  if (o.fastsim_strips < 2 || o.fastsim_elements < 2)
    Invalid("FASTSIM", "grid", std::min(o.fastsim_strips, o.fastsim_elements), "at least 2 strips and 2 elements");
  const double limit = Limit(p);
  if (!(limit > 0)) return {};
  const KalkerCoefficients k = KalkerLinearCoefficients(p.a / p.b, p.poisson, o.clamp_kalker);
  const double g = p.shear_modulus;
  const double l1 = 8.0 * p.a / (3.0 * g * k.c11), l2 = 8.0 * p.a / (3.0 * g * k.c22);
  const double l3 = kPi * p.a * p.a / (4.0 * g * std::sqrt(p.a * p.b) * k.c23);
  const double p0 = 2.0 * p.normal_force / (kPi * p.a * p.b);  // peak of the parabolic bound
  CreepForce f;
  const int ny = o.fastsim_strips, nx = o.fastsim_elements;
  const double dy = 2.0 * p.b / ny;
  for (int j = 0; j < ny; ++j) {
    const double y = -p.b + (j + 0.5) * dy;
    const double half = p.a * std::sqrt(std::max(0.0, 1.0 - (y / p.b) * (y / p.b)));
    if (half <= 0) continue;
    const double dx = 2.0 * half / nx;
    double px = 0.0, py = 0.0;
    for (int i = 0; i < nx; ++i) {
      // tractions at the element centres, from the leading edge x = half toward the trailing
      // edge: the rigid slip (xi - phi y, eta + phi x) builds traction opposite to it over the
      // distance from the previous centre (half an element for the first), and the traction is
      // bounded by mu p there (exact for the linear build-up in adhesion)
      const double x = half - (i + 0.5) * dx;
      const double step = i == 0 ? 0.5 * dx : dx;
      px -= (c.longitudinal / l1 - c.spin * y / l3) * step;
      py -= (c.lateral / l2 + c.spin * (x + 0.5 * step) / l3) * step;  // x at the step's middle
      const double bound = p.friction * p0 * std::max(0.0, 1.0 - (x / p.a) * (x / p.a) - (y / p.b) * (y / p.b));
      const double t = std::hypot(px, py);
      if (t > bound) {
        px *= bound / t;
        py *= bound / t;
      }
      const double area = dx * dy;
      f.fx += px * area;
      f.fy += py * area;
      f.mz += (x * py - y * px) * area;
    }
  }
  return f;
}

CreepForce CalcCreepForce(CreepLaw law, const ContactPatch& patch, const Creepages& c, const CreepOptions& o) {
  switch (law) {
    case CreepLaw::kLinear: return KalkerLinearForce(patch, c, o.clamp_kalker);
    case CreepLaw::kShenHedrickElkins: return ShenHedrickElkinsForce(patch, c, o.clamp_kalker);
    case CreepLaw::kPolach: return PolachForce(patch, c, o);
    case CreepLaw::kFastsim: return FastsimForce(patch, c, o);
  }
  return {};
}

}  // namespace raildyn
