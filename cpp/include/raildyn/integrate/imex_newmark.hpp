#pragma once
/// @file
/// Implicit-explicit Newmark method (T. J. R. Hughes, W. K. Liu, "Implicit-explicit finite
/// elements in transient analysis", J. Appl. Mech. 45, 1978, 371-378 and 375-378): the linear
/// track (linear_blocks.hpp: each rail with its sleepers and ballast blocks as one block, each
/// slab as one, with constant M_b and the K_b, C_b of the linear forces within the block: the beam,
/// the pads, the ballast and subgrade layers, the modal stiffness, the CA mortar) is integrated
/// implicitly, every other force (the contacts, the vehicle, the nonlinear elements, and the pads
/// between a rail and a slab) explicitly, evaluated at the predictor:
///   q~ = q_n + h v_n + h^2 (1/2 - beta) a_n,   v~ = v_n + h (1 - gamma) a_n,   s~ = s_n + h g_n
///   f~ = f(t_{n+1}, q~, v~, s~)      (every force, the blocks' -K_b q~ - C_b v~ included)
///   block coordinates:      (M_b + gamma h C_b + beta h^2 K_b) a_{n+1} = f~_b
///   every other coordinate: M a_{n+1} = f~
///   q_{n+1} = q~ + beta h^2 a_{n+1},  v_{n+1} = v~ + gamma h a_{n+1}
///   s_{n+1} = s_n + h ((1 - gamma) g_n + gamma g~)      (explicit trapezoidal, Heun for gamma = 1/2)
/// so the forces within a block act at t_{n+1} (f~_b - (gamma h C_b + beta h^2 K_b) a_{n+1} =
/// f_b(q_{n+1}, v_{n+1})). The blocks are solved in sequence (`sequential_blocks`, default): the
/// slabs and stiff groups first, then the rails with their contacts, each right-hand side less
/// the linear couplings to the blocks solved before it, (beta h^2 K_bj + gamma h C_bj) a_j, so a
/// rail's pads act on it at t_{n+1} and on the slab at the predictor (one block Gauss-Seidel
/// sweep). Split at the predictor on both sides (block Jacobi), the step is Newmark's with
/// M' = M - (beta h^2 K_off + gamma h C_off), indefinite once a coupling's beta h^2 k + gamma h c
/// passes the geometric mean of the masses it joins: the flagship's 9.8 kg rail nodes on 60 MN/m,
/// 50 kN s/m pads to the slabs' modes diverge near 8e-4 s (its last node, of half mass, first).
/// Explicit bodies joined by linear couplings stiff at the step (StiffBodyGroups: a wheelset and
/// its axle boxes on 1e9 N/m bearings) are one more dense block, A_G = M_G + gamma h C_G +
/// beta h^2 K_G (`implicit_stiff_couplings`). One evaluation and one solve per
/// block per step, each matrix factorised once (banded Cholesky for a rail and its sleepers ordered
/// along the track, the dense inverse for a slab, sparse LDL^T otherwise). With beta = 1/4,
/// gamma = 1/2 (default) the blocks' part is the trapezoidal rule, unconditionally stable and
/// second-order; the explicit part is stable for omega h < 2 where omega are the frequencies of the
/// explicit forces on their masses. A stiff pad between a light rail node and a sleeper must lie
/// within one block: split between two implicit blocks, its coupling is explicit and unstable when
/// stiff and damped (ROSE's 750 MN/m and 750 kN s/m pad on a 16 kg node at h = 1e-4 s: spectral
/// radius 1.22, split at the predictor); between a rail and a slab it is a coupling of two blocks
/// solved in sequence (docs/engine.md, "Blocks in sequence").
/// A contact on a flexible rail (a force element on a moving marker) couples a light rail point
/// to a wheel through a stiff spring; explicit, it would set the step (the sprung wheel on UIC60
/// diverges at 2.5e-4 s). It is taken implicitly through the tangent the element gives
/// (MarkerStiffness: per axis k and c, the axis's direction n and its point of action; a
/// spring-damper's k and c, the Hertz laws' dN/dpen along the normal), on both sides where the
/// element gives it on both markers and the far one is on an explicit body (a wheelset, a wheel;
/// `implicit_contacts`, default) or in a stiff group (then M_w below is the group's A_G), else on
/// the rail's side only. Every block with contacts and
/// those bodies are one system (a wheelset couples both rails' blocks):
///   (blockdiag(A_b, M_w) + sum_t kappa_t g_t g_t^T) a = f~,   g_t = J_w^T d_w - J_r^T d_r,
///   kappa_t = beta h^2 k_t + gamma h c_t,   d = [n; offset x n]
/// (J_r the moving marker's Jacobian now, J_w the body marker's), solved by the Sherman-Morrison-
/// Woodbury identity: x = A^-1 f~ (a banded solve per block; M_w^-1 f~_w is the body's explicit
/// acceleration), (K^-1 + G^T A^-1 G) y = G^T x, a = x - A^-1 G y, a block's A_b^-1 G from each
/// contact's influence columns A_b^-1 E on its moving element's rows (computed once for every
/// element of the block's rails). The contact's force at t_{n+1} is then f~_c - k g^T (q_{n+1} - q~) - c g^T (v_{n+1}
/// - v~) on both sides, its linearisation about the predictor: equal and opposite, and the wheel
/// on its contact spring (the flagship's 528 Hz wheelset roll, TTB-2D's tied wheel) no longer
/// limits the step; the rest of the body's forces stay explicit. Any kappa >= 0 keeps the scheme
/// consistent; the tangent keeps it stable. On the rail's side only, the wheel keeps f~_c and the
/// split limits the step (omega h < 0.45 to 0.9 on a light rail point). gamma > 1/2 (with
/// beta = (gamma + 1/2)^2 / 4) adds numerical dissipation at first order.
/// A Hertz contact (MarkerStiffness::exponent > 0: N = C max(pen, 0)^e along n) is solved to its
/// power law within the step, open or closed: the system reduces to the m terms,
/// u + W y(u) = G^T x with W = G^T A^-1 G, u = G^T a the approach accelerations and y(u) the
/// force increments F(pen~ + beta h^2 u) - F(pen~) (linear terms: kappa u), by Newton (per iteration a Cholesky
/// factorisation on the closed terms; SolvePowerLaws). The tangent alone, taken at the predictor for the whole step,
/// lost stability where the penetration changes within a step by as much as it is (a lightly
/// loaded second tread point: the flagship's 3e-4 s limit, a Nyquist-frequency mode of the rail
/// under the wheel), and a contact open at the predictor met the rail only at the next step.
/// `implicit_track = false`
/// keeps only the structures' own K_s, C_s implicit (the method before issue 16: pads, supports
/// and slabs explicit).
#include <Eigen/Cholesky>
#include <Eigen/SparseCholesky>

#include "raildyn/integrate/integrator.hpp"
#include "raildyn/model/banded.hpp"

namespace raildyn {

class ImexNewmarkIntegrator final : public FixedStepIntegrator {
 public:
  ImexNewmarkIntegrator(std::shared_ptr<const Model> model, const IntegratorOptions& options);
  std::string name() const override { return "imex_newmark"; }
  void Initialize(const State& initial) override;
  IntegratorStatistics Statistics() const override;
  /// a_{n+1}: the blocks' from their implicit solve, the explicit coordinates' M^-1 f~ (the
  /// accelerations the step advanced with; at the start M^-1 f of the initial state), unless
  /// IntegratorOptions::step_accelerations is off.
  const VectorX* accelerations() const override { return options_.step_accelerations ? &a_ : nullptr; }
  /// The explicit part's limits; they apply to every coordinate outside the implicit blocks.
  StabilityLimits stability_limits() const override;
  std::vector<char> explicit_coordinates() const override;

 private:
  using Sparse = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
  void Step() override;
  void BuildCouplings();  // each block's beta h^2 K + gamma h C to the blocks solved before it
  void FactorCapacitance(int m, const double* diagonal);  // s_ = w_ + diag(1 / diagonal), Cholesky in place
  void FactorInPlace(int m);                              // s_'s lower m x m <- its Cholesky factor L
  void SolveCapacitance(int m, double* x) const;          // x <- (L L^T)^-1 x with the factor
  void SolvePowerLaws(int m);                             // Newton for the terms' forces y_ (power-law terms)
  const State& current_state() const override { return x_; }
  void ShiftTrack(int shifts) override;
  State x_;
  State predicted_;
  Workspace ws_;
  VectorX a_, g_;
  // per implicit block: its coordinates and its factorised M_b + gamma h C_b + beta h^2 K_b, in
  // one of three forms
  struct ContactSlot {
    int slot = 0;          // the contact's wrench slot on the rail
    int moving = 0;        // its moving marker
    double sign = 1.0;     // +1 if the rail's marker is the element's marker 1 (g = g_1 - g_0)
    int partner_slot = -1;  // the element's other marker's slot, on a body solved with the rails
    int partner = -1;       // that body's system, into partners_ (-1: the rail side only)
    int partner_first = 0;  // the marker's first coordinate in it
    // A_b^-1 E on the rows E of its moving element now (first .. first + columns - 1 in q)
    int influence_first = -1, influence_columns = 0;
    std::vector<int> influence_rows;  // those rows in the block's order
    const double* influence = nullptr;  // size x influence_columns, by rows: in the block's table or own
    MatrixX own_influence;              // room for size x kLineMaxColumns (by rows), when the block keeps no table
    VectorX weights;                  // sum of its terms' g_t y_t this step, on those rows
    bool active = false;              // it has terms this step
  };
  // a body on the far side of contacts, solved with the rails' blocks: its system's coordinates
  // (its mass block, or the stiff group it is in) and their A^-1 (M_w^-1, or A_G^-1 of the group)
  struct Partner {
    int key = 0;  // its mass block, or the mass blocks' count + its group's block
    std::vector<int> coordinates;
    MatrixX inverse;
  };
  // one tangent term kappa g g^T of this step: g's rail part (block, its contact slot there, its
  // moving element's coordinates) and, if two-sided, its body part
  struct Term {
    double kappa = 0.0;
    // a power-law axis (MarkerStiffness::exponent > 0): its force beyond the tangent, solved by
    // Newton in SolvePowerLaws, open or closed
    double beta_h2 = 0.0, coefficient = 0.0, damping_h = 0.0;  // beta h^2, C, gamma h c
    double approach = 0.0, exponent = 0.0, force = 0.0;  // force: F(approach), at the predicted state
    int block = 0, contact = 0, first = 0, columns = 0;  // contact: into the block's contact_slots
    int partner = -1, partner_first = 0, partner_columns = 0;  // partner_first: in the body's mass block
  };
  // beta h^2 K + gamma h C from one earlier block's coordinates to a block's rows, dense on the
  // rows and columns that have entries
  struct Coupling {
    std::vector<int> rows;     // in the block's order
    std::vector<int> columns;  // in q
    bool contiguous = false;   // columns consecutive in q
    MatrixX values;
    VectorX gathered, product;
  };
  struct Block {
    int Local(int global) const;  // the coordinate's index in the block, or -1
    void Solve(double* x);        // x <- A^-1 x in the block's order
    void Couple(const VectorX& a, double* x);  // x -= the couplings' products with a (sequential_blocks)
    std::vector<int> coordinates;  // into q, in the block's order
    std::vector<int> local;        // q index -> block index (-1 outside); non-contiguous blocks only
    int offset = 0, size = 0;      // first coordinate, count
    bool contiguous = false;       // coordinates == offset .. offset + size - 1
    int structures = 0, bodies = 0;
    bool group = false;  // explicit bodies joined by stiff linear couplings (StiffBodyGroups), not track
    std::vector<Coupling> couplings;  // beta h^2 K + gamma h C to the blocks solved before it (BuildCouplings)
    SymmetricBand band;                                     // a rail (with its sleepers) along the track
    MatrixX inverse;  // a body of up to kDenseLimit coordinates: the inverse (one vectorised product
                      // instead of two triangular substitutions; the matrix is SPD and well conditioned,
                      // M dominating)
    std::unique_ptr<Eigen::SimplicialLDLT<Sparse>> sparse;  // otherwise
    VectorX solution;                                       // the sparse or dense solve's result
    // the contacts on the block's rails and this step's tangent terms (SolveContacts)
    std::vector<ContactSlot> contact_slots;
    VectorX rhs;                  // r_b, then x_b = A_b^-1 r_b
    VectorX original;             // r_b, then r_b - G_b y (a banded block's second solve)
    // A_b^-1 E for every element of its structures, computed once (A_b is constant) when it
    // fits kInfluenceTableBytes: by the element's first row in the block, its first column in
    // the table (-1: none); else each contact solves its own when it enters an element. An
    // element's columns are one contiguous size x columns piece of the table, stored by rows
    MatrixX influence_table;
    std::vector<int> influence_table_column;
    VectorX column;               // one influence column, for a block without a band
    int first_term = 0, step_terms = 0;  // this step's terms first_term .. + step_terms - 1
    int terms = 0;                // most terms in one step
  };
  void SolveContacts(double beta_h2, double gamma_h);
  void UpdateInfluence(Block& b, ContactSlot& c, int first, int columns);
  long influence_updates_ = 0;  // influence solves (the tables' included)
  int couplings_ = 0;           // the blocks' coupling entries
  static constexpr int kPartnerMaxColumns = 16;
  std::vector<Partner> partners_;
  std::vector<Term> terms_;      // capacity: 6 per contact slot
  MatrixX term_values_;          // kLineMaxColumns x capacity: g's rail part
  MatrixX partner_values_;       // kPartnerMaxColumns x capacity: g's body part
  MatrixX partner_w_;            // kDenseLimit x capacity: M_w^-1 g_w on the body's mass block
  MatrixX w_;                    // W = G^T A^-1 G (lower)
  MatrixX s_;                    // the Cholesky factor of K^-1 + W (lower); the power-law Newton's I + S W_CC S
  VectorX y_;                    // G^T x, then the terms' force increments y
  VectorX b_, u_, r_, d_;        // the power-law Newton's G^T x, approach accelerations, step, slopes
  VectorX z_, root_;             // its closed terms' step and D^1/2
  std::vector<int> closed_;      // its closed terms (D > 0)
  long contact_newton_iterations_ = 0, contact_newton_steps_ = 0;
  int contact_newton_most_ = 0;
  bool any_contacts_ = false;
  std::vector<char> skip_mass_blocks_;  // per mass block: solved here, not by the evaluation
  static constexpr int kDenseLimit = 64;
  static constexpr double kInfluenceTableBytes = 64e6;  // per block
  void SolveInfluence(Block& b, int first, int columns, double* out);  // A_b^-1 E into out (size x columns)
  void BuildInfluenceTables();
  static constexpr int kMaxBandwidth = 32;
  std::vector<Block> blocks_;
  VectorX rhs_;
  long evaluations_ = 0;
};

}  // namespace raildyn
