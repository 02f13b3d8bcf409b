// The fast paths of the step loop: banded structure matrices, the assembled linear spring-dampers
// (EvaluationScope::kDynamics) and the implicit-explicit Newmark integrator. Each is checked
// against the general path it replaces or against a closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "raildyn/force/series_spring_damper.hpp"
#include "raildyn/force/tied_point_contact.hpp"
#include "raildyn/integrate/integrator.hpp"
#include "raildyn/io/simulation.hpp"
#include "raildyn/model/banded.hpp"
#include "raildyn/model/errors.hpp"
#include "raildyn/model/evaluate.hpp"
#include "sample_models.hpp"

namespace raildyn {
namespace {

using Sparse = Structure::Sparse;

// A symmetric positive definite band matrix of half bandwidth b with random entries.
Sparse RandomBand(int n, int b, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i) {
    t.emplace_back(i, i, 4.0 * b + 1.0);
    for (int d = 1; d <= b && i + d < n; ++d) {
      const double v = u(gen);
      t.emplace_back(i + d, i, v);
      t.emplace_back(i, i + d, v);
    }
  }
  Sparse a(n, n);
  a.setFromTriplets(t.begin(), t.end());
  return a;
}

TEST(SymmetricBand, ProductAndSolveMatchDenseAlgebra) {
  // the unrolled interior rows (half bandwidths 1-8), the generic path (9), a band wider than
  // half the matrix (25: edge rows only)
  for (int b : {1, 3, 8, 9, 25}) {
    const Sparse a = RandomBand(40, b, 7u + static_cast<unsigned>(b));
    const MatrixX dense(a);
    SymmetricBand band;
    ASSERT_TRUE(SymmetricBand::FromSparse(a, 32, band));
    EXPECT_EQ(band.bandwidth(), b);
    const VectorX x = VectorX::LinSpaced(40, -1.0, 2.0);
    VectorX y = VectorX::Ones(40);
    band.MultiplyAdd(x.data(), y.data(), -2.0);
    EXPECT_LT((y - (VectorX::Ones(40) - 2.0 * dense * x)).norm(), 1e-12 * (dense * x).norm());
    // two bands in one pass (K q + C v), of the same and of another bandwidth
    const VectorX v = VectorX::LinSpaced(40, 3.0, -0.5);
    for (int bc : {b, b == 1 ? 2 : b - 1}) {
      const Sparse c = RandomBand(40, bc, 11u + static_cast<unsigned>(bc));
      SymmetricBand damping;
      ASSERT_TRUE(SymmetricBand::FromSparse(c, 32, damping));
      VectorX both = VectorX::Ones(40);
      SymmetricBand::MultiplyAdd(band, x.data(), &damping, v.data(), both.data(), -2.0);
      const VectorX expected = VectorX::Ones(40) - 2.0 * (dense * x + MatrixX(c) * v);
      EXPECT_LT((both - expected).norm(), 1e-12 * expected.norm()) << "b = " << b << ", c = " << bc;
    }
    ASSERT_TRUE(band.FactorCholesky());
    VectorX z = x;
    band.SolveInPlace(z.data());
    EXPECT_LT((dense * z - x).norm(), 1e-12 * x.norm());
  }
  SymmetricBand band;
  // many right-hand sides by rows (the unrolled counts 2-9 and the run-time path beyond)
  for (int b : {1, 3, 5}) {
    const Sparse a = RandomBand(40, b, 3u);
    ASSERT_TRUE(SymmetricBand::FromSparse(a, 16, band));
    ASSERT_TRUE(band.FactorCholesky());
    const MatrixX dense = MatrixX(a);
    for (int m : {1, 2, 5, 9, 12}) {
      const MatrixX rhs = MatrixX::Random(40, m);
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> x = rhs;
      band.SolveInPlace(x.data(), m);
      EXPECT_LT((dense * MatrixX(x) - rhs).norm(), 1e-12 * rhs.norm()) << "b = " << b << ", m = " << m;
    }
  }
  EXPECT_FALSE(SymmetricBand::FromSparse(RandomBand(40, 9, 1u), 4, band));
  EXPECT_TRUE(band.empty());
  Sparse indefinite = RandomBand(10, 2, 3u);
  indefinite.coeffRef(4, 4) = -1.0;
  ASSERT_TRUE(SymmetricBand::FromSparse(indefinite, 16, band));
  EXPECT_FALSE(band.FactorCholesky());
}

// A chain of bodies on spring-dampers with preloads and gravity: every element is assembled.
std::shared_ptr<const Model> PreloadedChain() {
  ModelBuilder b(9.81);
  MarkerIndex previous = b.AddGroundMarker("ground", Vector3::Zero());
  for (int i = 0; i < 4; ++i) {
    const BodyIndex body = b.AddBody(Body("mass_" + std::to_string(i), 2.0 + i, Matrix3::Identity() * (1.0 + i),
                                         {"y", "z", "roll"}, Vector3(0.0, 0.0, 0.5 * i)));
    const MarkerIndex top = b.AddMarker("top_" + std::to_string(i), body, Vector3(0.1, 0.2, -0.1));
    SpringDamperParams p;
    p.stiffness << 0.0, 3e3, 1e4 * (i + 1), 50.0, 0.0, 0.0;
    p.damping << 0.0, 5.0, 20.0, 0.5, 0.0, 0.0;
    p.preload << 0.0, 1.0, -10.0 * (i + 1), 0.2, 0.0, 0.0;
    b.AddForceElement(std::make_shared<SpringDamper>("spring_" + std::to_string(i), previous, top, p));
    previous = b.AddMarker("bottom_" + std::to_string(i), body, Vector3(-0.1, 0.0, 0.1));
  }
  return b.Finalize();
}

// A modal body of 3 + 12 coordinates (a slab) coupled by spring-dampers at four interface nodes
// to a two-node structure (a rail), to a rigid body and to the ground: its cross terms with the
// rail and the body go into AssembledLinearForces::Coupling.
std::shared_ptr<const Model> ModalSlabOnRail() {
  ModelBuilder b(9.81);
  ModalData modal;
  const int modes = 12;
  for (int k = 0; k < modes; ++k) {
    modal.mode_names.push_back("mode" + std::to_string(k));
    modal.frequencies.conservativeResize(k + 1);
    modal.frequencies[k] = 20.0 + 15.0 * k;
    modal.damping_ratios.conservativeResize(k + 1);
    modal.damping_ratios[k] = 0.02;
  }
  for (int i = 0; i < 4; ++i) {
    InterfaceNode node;
    node.name = "seat" + std::to_string(i);
    node.position = Vector3(-1.5 + i, i % 2 ? 0.75 : -0.75, -0.1);
    node.shapes = MatrixX::Zero(6, modes);
    for (int k = 0; k < modes; ++k) node.shapes(2, k) = std::sin(0.7 * (i + 1) * (k + 1));
    modal.nodes.push_back(node);
  }
  const BodyIndex slab = b.AddBody(Body("slab", 8000.0, Matrix3::Identity() * 4000.0, {"z", "roll", "pitch"},
                                        Vector3::Zero(), modal));
  std::vector<StructureNode> nodes(2);
  for (int i = 0; i < 2; ++i) {
    nodes[static_cast<size_t>(i)].name = "n" + std::to_string(i);
    nodes[static_cast<size_t>(i)].coordinates[2] = i;
  }
  Sparse k(2, 2);
  k.insert(0, 0) = 1e6;
  k.insert(1, 1) = 1e6;
  const StructureIndex rail = b.AddStructure(Structure("rail", {"w0", "w1"}, VectorX::Constant(2, 10.0), k, 1e-4 * k, nodes));
  const BodyIndex box = b.AddBody(Body("box", 300.0, Matrix3::Identity() * 20.0, {"y", "z", "roll"}, Vector3(0, 0, -0.5)));
  const MarkerIndex ground = b.AddGroundMarker("ground", Vector3::Zero());
  SpringDamperParams pad;
  pad.stiffness << 0.0, 2e7, 6e7, 1e4, 0.0, 0.0;
  pad.damping << 0.0, 1e4, 5e4, 10.0, 0.0, 0.0;
  pad.preload << 0.0, 0.0, -500.0, 0.0, 0.0, 0.0;
  for (int i = 0; i < 4; ++i) {
    const MarkerIndex seat = b.AddNodeMarker("seat" + std::to_string(i), slab, "seat" + std::to_string(i));
    const MarkerIndex upper = i < 2 ? b.AddStructureNodeMarker("rail_n" + std::to_string(i), rail, "n" + std::to_string(i))
                                    : b.AddMarker("box_" + std::to_string(i), box, Vector3(0.2 * i, 0.1, 0.3));
    b.AddForceElement(std::make_shared<SpringDamper>("pad" + std::to_string(i), seat, upper, pad));
    b.AddForceElement(std::make_shared<SpringDamper>("mortar" + std::to_string(i), ground, seat,
                                                     samples::VerticalSpringDamper(9e8, 8e4)));
  }
  return b.Finalize();
}

TEST(AssembledLinearForces, EqualTheElementByElementForces) {
  for (const auto& model : {PreloadedChain(), ModalSlabOnRail()}) {
    if (model->num_coordinates() > 12) {  // the slab's cross terms with the rail and the box
      EXPECT_EQ(model->linear_forces().couplings.size(), 1u);
    }
    EXPECT_EQ(model->linear_forces().dynamic_elements.size(), 0u);
    State s = model->MakeState();
    for (int i = 0; i < s.q.size(); ++i) {
      s.q[i] = 0.01 * std::sin(1.0 + i);
      s.v[i] = 0.1 * std::cos(2.0 + i);
    }
    Workspace all = model->MakeWorkspace(), dynamics = model->MakeWorkspace();
    Evaluate(*model, s, all, EvaluationScope::kAll);
    Evaluate(*model, s, dynamics, EvaluationScope::kDynamics);
    // the two scopes give the same accelerations bit for bit
    EXPECT_EQ((all.accelerations - dynamics.accelerations).norm(), 0.0);
    // and the assembled K, C, p give what the elements' wrenches give through J^T w
    VectorX reference = VectorX::Zero(model->num_coordinates());
    for (size_t slot = 0; slot < model->slot_markers().size(); ++slot) {
      const MarkerIndex m(model->slot_markers()[slot]);
      const Marker& mk = model->marker(m);
      if (mk.num_dofs == 0) continue;
      reference.segment(mk.dof_offset, mk.num_dofs) += model->MarkerJacobian(m).transpose() * all.element_wrenches[slot];
    }
    EXPECT_LT((all.f_elements - reference).norm(), 1e-12 * reference.norm());
    // kAll fills every element's outputs
    EXPECT_NE(all.element_outputs.norm(), 0.0);
  }
}

// Fixed-free chain of n lumped masses as one structure (implicit in imex_newmark) carrying a body
// on a spring at its free end (a linear spring: the body joins the implicit partition; `series`:
// the spring in series with a damper of 1e5 N s/m, not a linear element: the body is explicit).
std::shared_ptr<const Model> StructureWithBody(int n, double k_chain, double k_body, bool series = false) {
  ModelBuilder b(0.0);
  std::vector<StructureNode> nodes;
  std::vector<std::string> names;
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i) {
    StructureNode node;
    node.name = "n" + std::to_string(i);
    node.coordinates[2] = i;
    nodes.push_back(node);
    names.push_back("z[" + std::to_string(i) + "]");
    t.emplace_back(i, i, i + 1 < n ? 2 * k_chain : k_chain);
    if (i + 1 < n) {
      t.emplace_back(i, i + 1, -k_chain);
      t.emplace_back(i + 1, i, -k_chain);
    }
  }
  Sparse k(n, n);
  k.setFromTriplets(t.begin(), t.end());
  const StructureIndex s = b.AddStructure(Structure("chain", names, VectorX::Constant(n, 1.0), k, 1e-4 * k, nodes));
  const MarkerIndex end = b.AddStructureNodeMarker("end", s, "n" + std::to_string(n - 1));
  const BodyIndex body = b.AddBody(samples::VerticalMass("mass", 5.0));
  const MarkerIndex cg = b.AddMarker("mass_cg", body, Vector3::Zero());
  if (series)
    b.AddForceElement(std::make_shared<SeriesSpringDamper>("spring", end, cg, 2, k_body, 1e5));
  else
    b.AddForceElement(std::make_shared<SpringDamper>("spring", end, cg, samples::VerticalSpringDamper(k_body, 0.0)));
  return b.Finalize();
}

// Runs from rest but for a velocity of `moving` and a displacement of `displaced`.
State Run(const std::shared_ptr<const Model>& model, const IntegratorOptions& o, double t_end,
          std::pair<const char*, double> moving, std::pair<const char*, double> displaced,
          IntegratorStatistics* statistics = nullptr) {
  State s = model->MakeState();
  s.v[model->FindCoordinate(moving.first)] = moving.second;
  s.q[model->FindCoordinate(displaced.first)] = displaced.second;
  auto integrator = MakeIntegrator(model, o);
  integrator->Initialize(s);
  integrator->AdvanceTo(t_end, s);
  if (statistics) *statistics = integrator->Statistics();
  return s;
}

State Integrate(const std::shared_ptr<const Model>& model, const std::string& method, double h, double t_end) {
  IntegratorOptions o;
  o.method = method;
  o.step = h;
  return Run(model, o, t_end, {"mass.z", 0.1}, {"chain.z[3]", 1e-3});
}

TEST(ImexNewmark, SecondOrderAgainstTheImplicitNewmarkReference) {
  // chain: omega_max = 2 sqrt(k) = 2000 rad/s; body on its spring: sqrt(k_body / 5) = 20 rad/s
  const auto model = StructureWithBody(8, 1e6, 2e3);
  const State reference = Integrate(model, "newmark", 1e-6, 0.2);
  const double e1 = (Integrate(model, "imex_newmark", 2e-4, 0.2).q - reference.q).norm();
  const double e2 = (Integrate(model, "imex_newmark", 1e-4, 0.2).q - reference.q).norm();
  EXPECT_LT(e2, 1e-2 * reference.q.norm());
  EXPECT_NEAR(std::log2(e1 / e2), 2.0, 0.3);
}

TEST(ImexNewmark, StructureStableFarBeyondTheExplicitLimit) {
  // omega_max h = 2000 * 5e-3 = 10, five times central difference's limit of 2: the implicit
  // part stays bounded (its damping is stiffness-proportional, so the energy only decays)
  const auto model = StructureWithBody(8, 1e6, 2e3);
  const State s = Integrate(model, "imex_newmark", 5e-3, 2.0);
  EXPECT_TRUE(s.q.allFinite());
  EXPECT_LT(s.q.lpNorm<Eigen::Infinity>(), 0.1);
  EXPECT_THROW(Integrate(model, "zhai", 5e-3, 2.0), DivergenceError);
}

// A rail of n light nodes (a chain structure of k_chain), each on a stiff pad (k_pad, c_pad) to
// its own sleeper body (mass m_s, vertical), each sleeper on a soil spring (k_soil) to the
// ground, with a vehicle mass on a soft spring at the middle node: the linear track of
// linear_blocks.hpp (the structure and n track bodies) and one explicit body.
std::shared_ptr<const Model> RailOnSleepers(int n, double m_node, double k_pad, double c_pad, double m_s,
                                            double k_soil, bool nonlinear_sleeper = false,
                                            bool series_suspension = false) {
  ModelBuilder b(0.0);
  std::vector<StructureNode> nodes;
  std::vector<std::string> names;
  std::vector<Eigen::Triplet<double>> t;
  const double k_chain = 1e6;
  for (int i = 0; i < n; ++i) {
    StructureNode node;
    node.name = "n" + std::to_string(i);
    node.coordinates[2] = i;
    nodes.push_back(node);
    names.push_back("z[" + std::to_string(i) + "]");
    t.emplace_back(i, i, (i > 0 && i + 1 < n) ? 2 * k_chain : k_chain);
    if (i + 1 < n) {
      t.emplace_back(i, i + 1, -k_chain);
      t.emplace_back(i + 1, i, -k_chain);
    }
  }
  Sparse k(n, n);
  k.setFromTriplets(t.begin(), t.end());
  const StructureIndex s =
      b.AddStructure(Structure("rail", names, VectorX::Constant(n, m_node), k, Sparse(n, n), nodes));
  const MarkerIndex ground = b.AddGroundMarker("ground", Vector3::Zero());
  for (int i = 0; i < n; ++i) {
    const std::string id = std::to_string(i);
    const MarkerIndex node = b.AddStructureNodeMarker("node" + id, s, "n" + id);
    const BodyIndex sleeper = b.AddBody(samples::VerticalMass("sleeper" + id, m_s));
    const MarkerIndex top = b.AddMarker("sleeper" + id + "_top", sleeper, Vector3::Zero());
    b.AddForceElement(std::make_shared<SpringDamper>("pad" + id, top, node, samples::VerticalSpringDamper(k_pad, c_pad)));
    b.AddForceElement(std::make_shared<SpringDamper>("soil" + id, ground, top, samples::VerticalSpringDamper(k_soil, 0.0)));
    if (nonlinear_sleeper && i == 0)
      b.AddForceElement(std::make_shared<SeriesSpringDamper>("series" + id, ground, top, 2, 1e6, 1e3));
  }
  const BodyIndex car = b.AddBody(samples::VerticalMass("car", 500.0));
  const MarkerIndex cg = b.AddMarker("car_cg", car, Vector3::Zero());
  const MarkerIndex mid = b.AddStructureNodeMarker("mid", s, "n" + std::to_string(n / 2));
  if (series_suspension)  // not a linear element: the car stays explicit
    b.AddForceElement(std::make_shared<SeriesSpringDamper>("suspension", mid, cg, 2, 5e5, 2e4));
  else
    b.AddForceElement(std::make_shared<SpringDamper>("suspension", mid, cg, samples::VerticalSpringDamper(5e5, 2e3)));
  return b.Finalize();
}

State IntegrateTrack(const std::shared_ptr<const Model>& model, const std::string& method, double h, double t_end,
                     bool implicit_track, IntegratorStatistics* statistics = nullptr) {
  IntegratorOptions o;
  o.method = method;
  o.step = h;
  o.implicit_track = implicit_track;
  return Run(model, o, t_end, {"car.z", 0.1}, {"rail.z[1]", 1e-4}, statistics);
}

TEST(ImexNewmark, TrackBodiesJoinTheImplicitPartition) {
  IntegratorStatistics st;
  IntegrateTrack(RailOnSleepers(6, 5.0, 7.5e8, 0.0, 140.0, 8e7), "imex_newmark", 1e-4, 1e-3, true, &st);
  EXPECT_EQ(st.at("implicit_structures"), 1.0);
  // the sleepers, and the car: it is carried on the rail by a linear spring-damper only
  EXPECT_EQ(st.at("implicit_bodies"), 7.0);
  EXPECT_EQ(st.at("implicit_coordinates"), 13.0);
  IntegrateTrack(RailOnSleepers(6, 5.0, 7.5e8, 0.0, 140.0, 8e7), "imex_newmark", 1e-4, 1e-3, false, &st);
  EXPECT_EQ(st.at("implicit_bodies"), 0.0);
  EXPECT_EQ(st.at("implicit_coordinates"), 6.0);
  // a sleeper with a nonlinear element on it stays explicit; the others are still reached
  IntegrateTrack(RailOnSleepers(6, 5.0, 7.5e8, 0.0, 140.0, 8e7, true), "imex_newmark", 1e-4, 1e-3, true, &st);
  EXPECT_EQ(st.at("implicit_bodies"), 6.0);
}

TEST(ImexNewmark, StiffPadsStableFarBeyondTheExplicitLimit) {
  // ROSE's pad (peer-cases.md 1.2): 750 MN/m and 750 kN s/m on a 5 kg rail node, omega =
  // sqrt(k / m) = 12 247 rad/s; at h = 2.5e-4 s omega h = 3.1, beyond central difference's 2, and
  // c h / m = 37. With rail and sleepers in one implicit block it stays bounded; with the pads
  // explicit it diverges.
  const auto model = RailOnSleepers(8, 5.0, 7.5e8, 7.5e5, 140.0, 7.9e7);
  const State s = IntegrateTrack(model, "imex_newmark", 2.5e-4, 1.0, true);
  EXPECT_TRUE(s.q.allFinite());
  EXPECT_LT(s.q.lpNorm<Eigen::Infinity>(), 1e-2);
  EXPECT_THROW(IntegrateTrack(model, "imex_newmark", 2.5e-4, 1.0, false), DivergenceError);
}

TEST(ImexNewmark, ImplicitTrackConvergesToTheImplicitNewmarkReference) {
  // rail and sleepers one implicit block (pads 60 MN/m, 50 kN s/m: omega up to 3.6e3 rad/s), the
  // car explicit on a series spring-damper: the error falls as h^2 (the explicit car's coupling
  // acts at the predictor, q~ - q_n+1 = -beta h^2 a). The reference is Newmark's fully implicit
  // method at h = 1e-7 s; 20 ms keep the phase error of the fastest mode (omega h)^2 / 12 small.
  const auto model = RailOnSleepers(6, 5.0, 6e7, 5e4, 140.0, 8e7, false, true);
  const State reference = IntegrateTrack(model, "newmark", 1e-7, 0.02, true);
  const double e1 = (IntegrateTrack(model, "imex_newmark", 2e-5, 0.02, true).q - reference.q).norm();
  const double e2 = (IntegrateTrack(model, "imex_newmark", 1e-5, 0.02, true).q - reference.q).norm();
  EXPECT_LT(e2, 1e-2 * reference.q.norm());
  EXPECT_NEAR(std::log2(e1 / e2), 2.0, 0.3);
}

// The wheel of samples::WheelOnTrack tied to its rail point (TiedPointContact) at f_tie:
// k = m (2 pi f)^2 on the 900 kg wheel (1 kHz: 3.55e10 N/m).
template <int Frequency>
std::shared_ptr<ForceElement> Tie(MarkerIndex rail_point, MarkerIndex axle) {
  TiedPointContactParams p;
  p.stiffness = 900.0 * std::pow(2.0 * M_PI * Frequency, 2);
  return std::make_shared<TiedPointContact>("contact", rail_point, axle, p);
}

State RunWheel(const std::shared_ptr<const Model>& model, double h, bool implicit_contacts,
               IntegratorStatistics* statistics = nullptr) {
  IntegratorOptions o;
  o.method = "imex_newmark";
  o.step = h;
  o.implicit_contacts = implicit_contacts;
  return Run(model, o, 0.05, {"wheel.z", 1e-4}, {"rail.w[20]", 1e-4}, statistics);
}

TEST(ImexNewmark, ContactsImplicitOnBothSidesRemoveTheTiesStepLimit) {
  // The tie at omega_tie h = 2 pi 1000 x 2.5e-4 = 1.57: the rail side implicit and the wheel
  // explicit, the split is unstable beyond omega_tie h = 0.45 (bench/peers/README.md, "The tied
  // wheel"); with the wheel solved with the rail through the tie's tangent it is stable, bounded,
  // and the wheel's and the rail's deflection under it within 5 % of the same method at 2.5e-6 s
  // (omega h = 0.016; the trapezoidal rule's phase error on the tie's own mode, excited by the
  // start, is in the rail's rotations). A consistency check:
  // the explicit methods need h < 1e-6 s for this rail's rotary inertia, the implicit ones do not
  // take moving markers.
  const auto model = samples::WheelOnTrack(Tie<1000>);
  EXPECT_THROW(RunWheel(model, 2.5e-4, false), DivergenceError);
  IntegratorStatistics st;
  const State s = RunWheel(model, 2.5e-4, true, &st);
  EXPECT_EQ(st.at("implicit_contact_bodies"), 1.0);
  const State reference = RunWheel(model, 2.5e-6, true);
  const int wheel = model->FindCoordinate("wheel.z"), rail = model->FindCoordinate("rail.w[20]");
  EXPECT_NEAR(s.q[wheel], reference.q[wheel], 0.05 * std::abs(reference.q[wheel]));
  EXPECT_NEAR(s.q[rail], reference.q[rail], 0.05 * std::abs(reference.q[rail]));
  EXPECT_LT(s.q.lpNorm<Eigen::Infinity>(), 2.0 * reference.q.lpNorm<Eigen::Infinity>());
}

TEST(ImexNewmark, ContactsImplicitOnBothSidesKeepSecondOrder) {
  // the 250 Hz tie, both sides implicit: the error against the same method at 1e-6 s falls as h^2
  const auto model = samples::WheelOnTrack(Tie<250>);
  const State reference = RunWheel(model, 1e-6, true);
  const double e1 = (RunWheel(model, 1e-4, true).q - reference.q).norm();
  const double e2 = (RunWheel(model, 5e-5, true).q - reference.q).norm();
  EXPECT_LT(e2, 1e-2 * reference.q.norm());
  EXPECT_NEAR(std::log2(e1 / e2), 2.0, 0.3);
}

// Every sample of a run of `o` from `start` over `steps` steps (one sample per step) of `channels`.
std::vector<std::vector<double>> EveryStep(const std::shared_ptr<const Model>& model, const IntegratorOptions& o,
                                           int steps, const std::vector<SensorSpec>& channels, State start) {
  RunOptions run;
  run.t_end = o.step * steps;
  run.output_interval = o.step;
  Simulation sim(model, MakeIntegrator(model, o), ResolveSensors(*model, channels), run);
  std::vector<std::vector<double>> rows;
  sim.Run(start, [&](const double*, const double* values, int n, int nc) {
    for (int i = 0; i < n; ++i) rows.emplace_back(values + static_cast<size_t>(i) * nc, values + static_cast<size_t>(i + 1) * nc);
  }, nullptr);
  return rows;
}

// The wheel of samples::WheelOnTrack (Hertz contact N = (pen / 4e-8)^1.5, its weight) starting
// `gap` above its rail at `speed` downwards: per step its acceleration from the step, and N and
// the penetration at the step's end state.
std::vector<std::vector<double>> WheelRun(double h, int steps, double gap, double speed) {
  const auto model = samples::WheelOnTrack();
  IntegratorOptions o;
  o.method = "imex_newmark";
  o.step = h;
  State s = model->MakeState();
  s.q[model->FindCoordinate("wheel.z")] = -gap;  // z down: above its rail
  s.v[model->FindCoordinate("wheel.z")] = speed;
  return EveryStep(model, o, steps,
                   {{"a", "coordinate_acceleration", "wheel.z", ""}, {"N", "force", "contact", "N"},
                    {"pen", "force", "contact", "penetration"}},
                   s);
}

TEST(ImexNewmark, HertzContactsSolvedToTheirPowerLawWithinTheStep) {
  // The wheel's only forces are its weight W and the contact, so Newmark's step has
  // m a_{n+1} = W - N(pen_{n+1}) exactly when the contact's power law is solved with the step
  // (SolvePowerLaws); the linearly implicit step (the tangent at the predicted state) leaves
  // N_p + k_p (pen_{n+1} - pen_p) in its place, off by the law's curvature, and a contact open at
  // the predicted state met the rail only at the next step (one Newton iteration instead of
  // SolvePowerLaws' 12: 0.40 W on the worst step here; measured 1.2e-14 W with them). The wheel
  // starts 0.1 mm above its rail falling at 0.1 m/s, so the contact closes within a step and
  // bounces (55 of 400 steps open); h = 5e-4 s. Consistency check: to 1e-6 of W on every step.
  const double m = 900.0, w = m * 9.81;
  const auto rows = WheelRun(5e-4, 400, 1e-4, 0.1);
  int open = 0, closed = 0;
  double worst = 0.0;
  for (const auto& r : rows) {
    worst = std::max(worst, std::abs(m * r[0] - (w - r[1])));
    (r[2] > 0.0 ? closed : open) += 1;
  }
  EXPECT_LT(worst, 1e-6 * w);
  EXPECT_GT(open, 0);
  EXPECT_GT(closed, 100);
}

TEST(ImexNewmark, BodiesOnStiffCouplingsSolvedAsOneGroup) {
  // A 150 kg axle box on a 1e9 N/m bearing under the 900 kg wheel of samples::WheelOnTrack: the
  // pair's omega = sqrt(k (1/m_w + 1/m_b)) = 2789 rad/s, so at h = 1e-3 s omega h = 2.8, past the
  // explicit limit of 2 (lambda = beta h^2 k / sqrt(m_w m_b) = 0.68 > kStiffCoupling). Explicit,
  // the box diverges; as one implicit group with the wheel (StiffBodyGroups), solved with the rail
  // through the contact's Woodbury, the run is stable and the wheel's deflection after 0.2 s is
  // within 2 % of the explicit coordinates at h = 2e-5 s (omega h = 0.056). A consistency check.
  const auto model = samples::WheelOnTrack(samples::FlatWheelRailContact, 150.0, 1e9);
  IntegratorOptions o = samples::Method("imex_newmark", 1e-3);
  IntegratorStatistics st;
  const State grouped = raildyn::Run(model, o, 0.2, {"wheel.z", 0.0}, {"box.z", 0.0}, &st);
  EXPECT_EQ(st.at("implicit_stiff_groups"), 1.0);
  EXPECT_EQ(st.at("implicit_contact_bodies"), 1.0);
  o.implicit_stiff_couplings = false;
  EXPECT_THROW(raildyn::Run(model, o, 0.2, {"wheel.z", 0.0}, {"box.z", 0.0}), DivergenceError);
  o.step = 2e-5;
  const State reference = raildyn::Run(model, o, 0.2, {"wheel.z", 0.0}, {"box.z", 0.0}, &st);
  EXPECT_EQ(st.at("implicit_stiff_groups"), 0.0);  // lambda 2.7e-4 at this step: explicit
  const int wheel = model->FindCoordinate("wheel.z");
  EXPECT_GT(reference.q[wheel], 1e-5);  // settled on its rail
  EXPECT_NEAR(grouped.q[wheel], reference.q[wheel], 0.02 * reference.q[wheel]);
}

TEST(ImexNewmark, ABodyStiffOnItsOwnIsAGroupOfOne) {
  // A 10 kg mass on a 1e8 N/m spring to the ground: no coupling to another body, omega h = 3.2 at
  // h = 1e-3 s (mu = beta h^2 k / m = 2.5 > kStiffSelf). Explicit it diverges; as a group of one
  // (its spring implicit) the trapezoidal rule keeps the undamped oscillation's amplitude, 1 mm,
  // over 1 s. Closed form: the energy of an undamped oscillator is constant.
  const auto model = samples::MassSpringDamper(10.0, 1e8, 0.0);
  IntegratorOptions o = samples::Method("imex_newmark", 1e-3);
  IntegratorStatistics st;
  const State s = raildyn::Run(model, o, 1.0, {"mass.z", 0.0}, {"mass.z", 1e-3}, &st);
  EXPECT_EQ(st.at("implicit_stiff_groups"), 1.0);
  const double w = std::sqrt(1e8 / 10.0);
  // beta = 1/4, gamma = 1/2 keep m v^2 / 2 + k q^2 / 2 exactly on a linear undamped oscillator
  // (measured 7e-17 m off after 1000 steps)
  EXPECT_NEAR(std::hypot(s.q[0], s.v[0] / w), 1e-3, 1e-12);
  o.implicit_stiff_couplings = false;
  EXPECT_THROW(raildyn::Run(model, o, 1.0, {"mass.z", 0.0}, {"mass.z", 1e-3}), DivergenceError);
}

TEST(ImexNewmark, BlocksSolvedInSequenceStableWhereTheirSplitIsNot) {
  // ModalSlabOnRail: two 10 kg rail nodes on 60 MN/m, 50 kN s/m pads to a modal slab of unit
  // modal masses (its own block). Split at the predictor (block Jacobi), the step's M' = M -
  // (beta h^2 K_off + gamma h C_off) is indefinite once beta h^2 k + gamma h c exceeds the
  // geometric mean of the masses it joins (40 kg at 1e-3 s against 10 kg rail nodes): the run
  // diverges. Solved in sequence (the rail's right-hand side with the slab's a_{n+1}), the step is
  // stable at 1e-3 s, within 1e-4 of Newmark's fully implicit method at the same step after 1 s,
  // and converges to it at the second order (1e-4 and 5e-5 s against 1e-6 s over 20 ms). A
  // consistency check (docs/engine.md, "Blocks in sequence").
  const auto model = ModalSlabOnRail();
  IntegratorOptions o = samples::Method("imex_newmark", 1e-3);
  IntegratorStatistics st;
  const State s = raildyn::Run(model, o, 1.0, {"rail.w0", 0.01}, {"slab.mode0", 1e-4}, &st);
  EXPECT_GT(st.at("implicit_block_couplings"), 0.0);
  o.method = "newmark";
  const State implicit = raildyn::Run(model, o, 1.0, {"rail.w0", 0.01}, {"slab.mode0", 1e-4});
  EXPECT_LT((s.q - implicit.q).norm(), 1e-4 * implicit.q.norm());  // measured 1e-7
  o.method = "imex_newmark";
  o.sequential_blocks = false;
  EXPECT_THROW(raildyn::Run(model, o, 1.0, {"rail.w0", 0.01}, {"slab.mode0", 1e-4}), DivergenceError);
  o.sequential_blocks = true;
  const auto at = [&](const std::string& method, double h) {
    o.method = method;
    o.step = h;
    return raildyn::Run(model, o, 0.02, {"rail.w0", 0.01}, {"slab.mode0", 1e-4}).q;
  };
  const VectorX reference = at("newmark", 1e-6);
  const double e1 = (at("imex_newmark", 1e-4) - reference).norm(), e2 = (at("imex_newmark", 5e-5) - reference).norm();
  EXPECT_LT(e2, 1e-2 * reference.norm());
  EXPECT_NEAR(std::log2(e1 / e2), 2.0, 0.3);
}

// Every sample of a run of `method` over `steps` steps of h (one sample per step) of the
// channels: the body's velocity and acceleration, the chain node's acceleration.
std::vector<std::vector<double>> SampledRun(const std::shared_ptr<const Model>& model, const std::string& method,
                                            double h, int steps, bool step_accelerations) {
  IntegratorOptions o;
  o.method = method;
  o.step = h;
  o.step_accelerations = step_accelerations;
  State s = model->MakeState();
  s.v[model->FindCoordinate("mass.z")] = 0.1;
  s.q[model->FindCoordinate("chain.z[3]")] = 1e-3;
  return EveryStep(model, o, steps,
                   {{"v", "coordinate_rate", "mass.z", ""}, {"a", "coordinate_acceleration", "mass.z", ""},
                    {"node", "coordinate_acceleration", "chain.z[3]", ""}},
                   s);
}

TEST(ImexNewmark, SampledAccelerationsAreTheSteps) {
  // The acceleration channels read the step's own a_{n+1} (no evaluation per sample), the value
  // the update v_{n+1} = v_n + h ((1 - gamma) a_n + gamma a_{n+1}) used: the sampled velocity and
  // acceleration satisfy it to rounding. The evaluation at the state (step_accelerations off)
  // gives the explicit body (on a stiff series spring-damper, 632 rad/s) M^-1 f at
  // (q_{n+1}, v_{n+1}) instead, about k beta h^2 (a_body - a_end) / m away (a relative 1e-3
  // here). Against Newmark's implicit method at 1e-7 s both readings of both channels fall as h^2
  // (0.02 s: the chain's fastest mode, 2000 rad/s, keeps its phase error small).
  const auto model = StructureWithBody(8, 1e6, 2e6, true);
  const double h = 1e-4, gamma = 0.5;
  for (bool step : {true, false}) {
    const auto rows = SampledRun(model, "imex_newmark", h, 200, step);
    double residual = 0.0, largest = 0.0;
    for (size_t n = 0; n + 1 < rows.size(); ++n) {
      const double a = (rows[n + 1][0] - rows[n][0] - h * (1.0 - gamma) * rows[n][1]) / (gamma * h);
      residual = std::max(residual, std::abs(a - rows[n + 1][1]));
      largest = std::max(largest, std::abs(rows[n + 1][1]));
    }
    if (step) EXPECT_LT(residual, 1e-9 * largest);
    else EXPECT_GT(residual, 1e-4 * largest);
  }
  const std::vector<double> reference = SampledRun(model, "newmark", 1e-7, 200000, true).back();
  for (bool step : {true, false}) {
    for (int channel : {1, 2}) {
      const double ref = reference[static_cast<size_t>(channel)];
      const double e1 = std::abs(SampledRun(model, "imex_newmark", 2e-5, 1000, step).back()[channel] - ref);
      const double e2 = std::abs(SampledRun(model, "imex_newmark", 1e-5, 2000, step).back()[channel] - ref);
      EXPECT_LT(e2, 1e-2 * std::abs(ref)) << channel;
      EXPECT_NEAR(std::log2(e1 / e2), 2.0, 0.3) << channel;
    }
  }
}

TEST(ImexNewmark, RejectsParametersOutsideUnconditionalStability) {
  const auto model = StructureWithBody(4, 1e6, 2e3);
  IntegratorOptions o;
  o.method = "imex_newmark";
  o.step = 1e-4;
  o.gamma = 0.4;
  EXPECT_THROW(MakeIntegrator(model, o), ModelError);
  o.gamma = 0.5;
  o.beta = 0.1;
  EXPECT_THROW(MakeIntegrator(model, o), ModelError);
}

}  // namespace
}  // namespace raildyn
