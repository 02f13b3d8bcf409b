#pragma once
/// @file
/// Tangential wheel-rail contact: creep forces from the creepages on a Hertz ellipse
/// (docs/contact.md, "Tangential contact").
///
/// Conventions (Kalker): x rolling, y lateral; creepages xi (longitudinal), eta (lateral) [-] and
/// spin phi [1/m] are the rigid slip velocities of the wheel relative to the rail divided by the
/// rolling speed; the forces are those of the rail on the wheel, opposing the creepage:
///   Fx = -G a b C11 xi,   Fy = -G a b C22 eta - G (a b)^1.5 C23 phi     (linear theory)
/// a is the semi-axis in the rolling direction, b the lateral one. Every law here limits the
/// resultant tangential force to mu N.
#include <array>

namespace raildyn {

/// The contact patch and the materials.
struct ContactPatch {
  double a = 0.0;              ///< semi-axis along x [m]
  double b = 0.0;              ///< semi-axis along y [m]
  double normal_force = 0.0;   ///< N [N], >= 0
  double shear_modulus = 82e9; ///< combined G [Pa]
  double poisson = 0.28;       ///< combined nu [-]
  double friction = 0.3;       ///< mu [-]
};

struct Creepages {
  double longitudinal = 0.0;  ///< xi [-]
  double lateral = 0.0;       ///< eta [-]
  double spin = 0.0;          ///< phi [1/m]
};

struct CreepForce {
  double fx = 0.0;  ///< [N]
  double fy = 0.0;  ///< [N]
  double mz = 0.0;  ///< spin moment [N m] (FASTSIM only; 0 for the other laws)
};

/// Kalker's linear creep coefficients C11, C22, C23 (Kalker 1990, Table E.3, as tabulated in
/// CONTACT): piecewise linear in g = a/b (a <= b) or b/a (a > b) between the table's rows, and in
/// nu through the parabola in 1/C on nu = 0, 0.25, 0.5 (CONTACT's interpolation). Throws
/// ModelError for a/b outside 0.1 to 10 (unless `clamp`: then the end rows are used) or nu outside
/// 0 to 0.5.
struct KalkerCoefficients {
  double c11 = 0.0, c22 = 0.0, c23 = 0.0;
};
KalkerCoefficients KalkerLinearCoefficients(double a_over_b, double poisson, bool clamp = false);

enum class CreepLaw { kLinear, kShenHedrickElkins, kPolach, kFastsim };

/// Options of the laws: FASTSIM's grid (strips across, elements along each strip) and Polach's
/// reduction factors k_A (adhesion) and k_S (slip), 1 for the original law.
struct CreepOptions {
  bool clamp_kalker = false;  ///< use the table's end rows beyond a/b = 0.1 ... 10 (flange contacts)
  int fastsim_strips = 40;
  int fastsim_elements = 40;
  double polach_ka = 1.0;
  double polach_ks = 1.0;
};

/// Throws ModelError naming the field for a patch with a, b <= 0, N < 0, mu < 0, or G <= 0.
void ValidatePatch(const ContactPatch& patch);

/// Linear theory, the resultant capped at mu N (scaled along its direction).
CreepForce KalkerLinearForce(const ContactPatch& patch, const Creepages& c, bool clamp = false);
/// Shen, Hedrick and Elkins (1983): the linear force F scaled to
/// mu N (f - f^2 / 3 + f^3 / 27), f = |F| / (mu N), for f <= 3, and to mu N beyond. Spin enters
/// only through the linear lateral term G (ab)^1.5 C23 phi, saturated with the rest: close to the
/// exact theory for the small spin of tread contacts, far above it at large spin (flange
/// contacts), where the exact spin force falls off (docs/contact.md). Kept as published.
CreepForce ShenHedrickElkinsForce(const ContactPatch& patch, const Creepages& c, bool clamp = false);
/// Polach's method with spin (O. Polach, "A fast wheel-rail forces calculation computer code",
/// Vehicle System Dynamics 33 Suppl. (2000) 728-739, eqs. for the creep and the spin part; the
/// reduction factors k_A, k_S of O. Polach, "Creep forces in simulations of traction vehicles
/// running on adhesion limit", Wear 258 (2005) 992-1000, act on the creep part). Written in
/// raildyn's signs (forces opposing the creepages); Polach writes them along the creepages.
///   resultant creepage:  s_yC = eta + phi a if |eta + phi a| > |eta|, else eta;
///                        s_C = sqrt(xi^2 + s_yC^2),  s = sqrt(xi^2 + eta^2)
///   creep part:          F = (2 mu N / pi) (k_A e / (1 + (k_A e)^2) + atan(k_S e)),
///                        e = (2/3) C pi a^2 b s_C / (mu N),
///                        C = 3 G / (8 a) sqrt((C11 xi / s)^2 + (C22 eta / s)^2)  (0 when s = 0),
///                        Fx = -F xi / s_C,  Fy_creep = -F eta / s_C
///   spin part:           Fy_spin = (9/16) a mu N K_M K_S phi / s_C,  K_S = 1 + 6.3 (1 - exp(-a/b)),
///                        K_M = |e_M| (delta^3/3 - delta^2/2 + 1/6) - (1/3) sqrt((1 - delta^2)^3) <= 0,
///                        delta = (e_M^2 - 1) / (e_M^2 + 1),
///                        e_M = (8/3) G b sqrt(a b) C23 |s_yC| / (K_S mu N)
///   Fy = Fy_creep + Fy_spin; the resultant, which the spin part can push past mu N, is capped at
///   mu N along its direction (raildyn's addition). Linear limit: Kalker's for pure xi, pure eta
///   (C11, C22) and pure spin (Fy = -G (a b)^1.5 C23 phi); for combined creepage the one
///   coefficient C splits the force as xi : eta. Continuous in phi, also where s_yC switches.
///   Against Kalker's exact theory: docs/contact.md, "The laws against the exact theory".
CreepForce PolachForce(const ContactPatch& patch, const Creepages& c, const CreepOptions& options = {});
/// FASTSIM (Kalker's simplified theory): the ellipse in strips along x, the traction built up
/// from the leading edge with flexibilities L1 = 8 a / (3 G C11), L2 = 8 a / (3 G C22),
/// L3 = pi a^2 / (4 G c C23), c = sqrt(a b), bounded by mu p(x, y) with the Hertz pressure
/// p = 2 N / (pi a b) (1 - x^2 / a^2 - y^2 / b^2) (FASTSIM's parabolic traction bound).
CreepForce FastsimForce(const ContactPatch& patch, const Creepages& c, const CreepOptions& options = {});

/// The chosen law.
CreepForce CalcCreepForce(CreepLaw law, const ContactPatch& patch, const Creepages& c,
                          const CreepOptions& options = {});

}  // namespace raildyn
