// Creep force laws (docs/contact.md, "Tangential contact"): Kalker's table, the linear limit of
// the saturating laws and FASTSIM, and Coulomb's limit.
#include <gtest/gtest.h>

#include <cmath>

#include "raildyn/contact/creep.hpp"
#include "raildyn/contact/wheel_rail_contact.hpp"
#include "raildyn/model/errors.hpp"

namespace raildyn {
namespace {

ContactPatch Patch() { return ContactPatch{6e-3, 4e-3, 80e3, 82e9, 0.28, 0.3}; }

TEST(KalkerTable, CircularContactAtQuarterPoissonIsTheTabulatedValue) {
  // Kalker 1990 Table E.3: C11 = 4.12, C22 = 3.67, C23 = 1.47 at a/b = 1, nu = 0.25
  const KalkerCoefficients k = KalkerLinearCoefficients(1.0, 0.25);
  EXPECT_NEAR(k.c11, 4.12, 1e-12);
  EXPECT_NEAR(k.c22, 3.67, 1e-12);
  EXPECT_NEAR(k.c23, 1.47, 1e-12);
  // between rows: linear in a/b (0.55 halfway between the rows 0.5 and 0.6, nu = 0 exactly)
  const KalkerCoefficients m = KalkerLinearCoefficients(0.55, 0.0);
  EXPECT_NEAR(m.c11, 0.5 * (2.88 + 2.98), 1e-12);
  // b/a rows: a/b = 2 is the row b/a = 0.5
  EXPECT_NEAR(KalkerLinearCoefficients(2.0, 0.5).c23, 2.96, 1e-12);
  EXPECT_THROW(KalkerLinearCoefficients(0.05, 0.25), ModelError);
  EXPECT_THROW(KalkerLinearCoefficients(1.0, 0.6), ModelError);
}

TEST(CreepLaws, LinearForceOpposesTheCreepage) {
  const ContactPatch p = Patch();
  const KalkerCoefficients k = KalkerLinearCoefficients(1.5, 0.28);
  const CreepForce f = KalkerLinearForce(p, Creepages{1e-5, 0.0, 0.0});
  EXPECT_NEAR(f.fx, -82e9 * 6e-3 * 4e-3 * k.c11 * 1e-5, 1e-9);
  EXPECT_EQ(f.fy, 0.0);
  const CreepForce s = KalkerLinearForce(p, Creepages{0.0, 0.0, 1e-4});
  EXPECT_NEAR(s.fy, -82e9 * std::pow(6e-3 * 4e-3, 1.5) * k.c23 * 1e-4, 1e-9);
}

TEST(CreepLaws, SaturatingLawsAgreeWithLinearAtSmallCreepage) {
  const ContactPatch p = Patch();
  for (const Creepages c : {Creepages{1e-6, 0, 0}, Creepages{0, 1e-6, 0}}) {
    const CreepForce lin = KalkerLinearForce(p, c);
    const double l = std::hypot(lin.fx, lin.fy);
    for (CreepLaw law : {CreepLaw::kShenHedrickElkins, CreepLaw::kPolach, CreepLaw::kFastsim}) {
      const CreepForce f = CalcCreepForce(law, p, c);
      EXPECT_NEAR(std::hypot(f.fx, f.fy) / l, 1.0, 1e-3) << static_cast<int>(law);
    }
  }
}

TEST(CreepLaws, AllSaturateAtCoulombsLimit) {
  const ContactPatch p = Patch();
  for (CreepLaw law : {CreepLaw::kLinear, CreepLaw::kShenHedrickElkins, CreepLaw::kPolach, CreepLaw::kFastsim}) {
    const CreepForce f = CalcCreepForce(law, p, Creepages{0.3, 0.4, 0.0});
    EXPECT_NEAR(std::hypot(f.fx, f.fy), 0.3 * 80e3, 0.3 * 80e3 * 1e-3) << static_cast<int>(law);
    EXPECT_LT(f.fx, 0.0);
    EXPECT_LT(f.fy, 0.0);
  }
}

TEST(CreepLaws, PolachWithSpin) {
  const ContactPatch p = Patch();
  const KalkerCoefficients k = KalkerLinearCoefficients(1.5, 0.28);
  // pure spin, small: Kalker's linear theory Fy = -G (ab)^1.5 C23 phi (Polach 2000's linear limit)
  const CreepForce s = PolachForce(p, Creepages{0.0, 0.0, 1e-4});
  const double linear = -82e9 * std::pow(6e-3 * 4e-3, 1.5) * k.c23 * 1e-4;
  EXPECT_NEAR(s.fy / linear, 1.0, 1e-4);
  EXPECT_EQ(s.fx, 0.0);
  // CONTACT examples/fastsim.ref_out case 1: the spin beats the lateral creepage, exact Fy = -14.94 kN
  const ContactPatch c{8e-3, 4e-3, 82e3, 82e9, 0.28, 0.3};
  const CreepForce f = PolachForce(c, Creepages{0.0, -6.25e-4, 0.625});
  EXPECT_LT(f.fy, 0.0);
  EXPECT_NEAR(f.fy / -14940.0, 1.0, 0.15);
  EXPECT_GT(PolachForce(c, Creepages{0.0, -6.25e-4, 0.0}).fy, 0.0);
  // continuous as the spin goes to 0, and bounded by mu N at any spin
  const CreepForce f0 = PolachForce(p, Creepages{3e-4, 4e-4, 0.0});
  for (double phi : {1e-9, -1e-9}) {
    const CreepForce g = PolachForce(p, Creepages{3e-4, 4e-4, phi});
    EXPECT_NEAR(g.fx, f0.fx, 1e-6 * std::abs(f0.fx));
    EXPECT_NEAR(g.fy, f0.fy, 1e-6 * std::abs(f0.fy));
  }
  for (double phi : {0.1, 1.0, 10.0, 100.0}) {
    const CreepForce g = PolachForce(p, Creepages{1e-3, -2e-3, phi});
    EXPECT_LE(std::hypot(g.fx, g.fy), 0.3 * 80e3 * (1 + 1e-12));
    EXPECT_TRUE(std::isfinite(g.fx) && std::isfinite(g.fy));
  }
}

TEST(CreepLaws, FastsimConvergesToTheLinearTheoryAsTheGridRefines) {
  const ContactPatch p = Patch();
  const double lin = KalkerLinearForce(p, Creepages{0, 0, 1e-4}).fy;
  double previous = 1.0;
  for (int n : {10, 20, 40}) {
    CreepOptions o;
    o.fastsim_strips = o.fastsim_elements = n;
    const double err = std::abs(FastsimForce(p, Creepages{0, 0, 1e-4}, o).fy / lin - 1.0);
    EXPECT_LT(err, previous);
    previous = err;
  }
  EXPECT_LT(previous, 1e-3);
}

TEST(CreepLaws, PatchErrorsNameTheField) {
  ContactPatch p = Patch();
  p.b = -1.0;
  try {
    ValidatePatch(p);
    FAIL() << "expected ModelError";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("field 'b'"), std::string::npos);
  }
}

}  // namespace
}  // namespace raildyn

namespace raildyn {
namespace {

TEST(WheelRailContactElement, RejectsBadParametersNamingTheField) {
  WheelRailContactParams p;
  p.speed = 10.0;
  p.table.y = {-0.01, 0.0, 0.01};
  for (auto* c : {&p.table.arm, &p.table.radius, &p.table.angle, &p.table.roll0, &p.table.drop0,
                  &p.table.compliance, &p.table.a1, &p.table.b1, &p.table.rail_u})
    *c = {0.46, 0.46, 0.46};
  p.side = 0;
  try {
    WheelRailContact("c", {MarkerIndex(0), MarkerIndex(1)}, p);
    FAIL() << "expected ModelError";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("field 'side'"), std::string::npos) << e.what();
  }
  p.side = 1;
  p.table.y = {-0.01, 0.0, 0.02};  // not uniform
  EXPECT_THROW(WheelRailContact("c", {MarkerIndex(0), MarkerIndex(1)}, p), ModelError);
}

}  // namespace
}  // namespace raildyn
