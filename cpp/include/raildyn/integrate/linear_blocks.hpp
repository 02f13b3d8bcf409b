#pragma once
/// @file
/// The linear track of a model as blocks for the implicit partition of imex_newmark.
///
/// The linear track is every structure (a rail) and every track body: a body on which no force
/// element acts but assembled linear spring-dampers and constant forces (no contact, no nonlinear
/// or series element, no moving marker), joined to a structure through such elements, directly
/// or through other track bodies (sleepers, ballast blocks, slabs on their CA mortar; a mass
/// carried on the rail by linear elements only). A vehicle is never reached: its wheels meet the
/// rails through contacts.
///
/// Blocks: the structures and the track bodies of at most kCoupledBodyLimit coordinates (rigid
/// sleepers, ballast blocks, point masses) that linear elements join form coupled blocks (a rail
/// with its sleepers and ballast), each solved as one system; a larger track body (a modal slab:
/// heave, roll, pitch and its bending modes) is a block of its own. Per block b, with q_b its
/// coordinates ordered along the track (by x: a rail's nodes and the sleepers under them
/// interleaved, so that the block is banded),
///   M_b        its mass (a structure's lumped or consistent mass, a body's mass matrix),
///   K_b, C_b   -df_b/dq_b, -df_b/dv_b of the linear forces among the block's own coordinates:
///              the beam's stiffness and damping, a modal body's omega^2 and 2 zeta omega, and,
///              with `elements`, the assembled spring-dampers' terms (a rail pad's coupling of
///              rail node and sleeper, its k on the rail node over a slab, the CA mortar's k on
///              the slab's coordinates).
/// imex_newmark integrates M_b a_b + C_b v_b + K_b q_b implicitly and the couplings between
/// blocks (a pad between a rail and a slab) explicitly (imex_newmark.hpp).
#include <string>
#include <vector>

#include <Eigen/SparseCore>

#include "raildyn/model/model.hpp"

namespace raildyn {

struct LinearBlock {
  using Sparse = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
  std::string name;              // its structures' names (a body's, if alone), and the count of bodies
  int structures = 0;            // structures in it
  int bodies = 0;                // bodies in it
  std::vector<int> coordinates;  // indices into q, in the block's order (along the track)
  Sparse mass, stiffness, damping;  // size x size, symmetric
  int size() const { return static_cast<int>(coordinates.size()); }
  /// True if `coordinates` are consecutive (a segment of q).
  bool contiguous() const;
};

/// Track bodies of at most this many coordinates join their structures' coupled block.
inline constexpr int kCoupledBodyLimit = 6;

/// The model's linear track blocks (see the file comment), in order of their first coordinate.
/// `track`: with the track bodies and the assembled spring-dampers' terms; else one block per
/// structure with its own K and C only (imex_newmark before issue 16).
std::vector<LinearBlock> LinearTrackBlocks(const Model& model, bool track);

/// A linear coupling between two explicit bodies i, j is stiff at the step h when
///   lambda_ij = || L_i^-1 (beta h^2 K_ij + gamma h C_ij) L_j^-T ||_2 > kStiffCoupling
/// (K_ij, C_ij the assembled linear terms between their coordinates, M = L L^T each body's mass):
/// a split coupling makes M' = M - (beta h^2 K_off + gamma h C_off) indefinite as lambda nears 1.
/// For a spring k between point masses lambda = beta h^2 k / sqrt(m_i m_j) and the pair's
/// omega h = 2 sqrt(lambda (m_i + m_j) / sqrt(m_i m_j)), at least 2 sqrt(2 lambda): 0.05 joins the
/// pair from omega h = 0.63 (equal masses) and leaves soft suspension explicit (the flagship's
/// primary suspension between an axle box and its frame: 0.028 at h = 1e-3 s).
inline constexpr double kStiffCoupling = 0.05;

/// A body is stiff on its own when mu_i = max eig L_i^-1 (beta h^2 K_ii + gamma h C_ii) L_i^-T
/// > kStiffSelf (K_ii, C_ii every assembled linear term on its coordinates): with beta = 1/4,
/// mu = (omega h)^2 / 4 for a mass on a spring, so 0.25 is omega h = 1, half the explicit limit.
/// It catches what lambda_ij misses: a light body on a stiff spring to the ground or to a heavy body.
inline constexpr double kStiffSelf = 0.25;

/// Groups of the explicit bodies (outside `track_coordinates`, rigid or modal, of at most
/// `max_size` coordinates in all) joined by linear couplings stiff at the step (a wheelset and its
/// axle boxes on their 1e9 N/m bearings: lambda 0.23 at h = 5e-4 s, 0.91 at 1e-3 s), and bodies stiff on their own (a group of one), each a block with its M, K, C
/// within it (the couplings' own terms on each body included), the bodies in model order. Bodies
/// with nothing stiff stay out.
std::vector<LinearBlock> StiffBodyGroups(const Model& model, double h, double beta, double gamma,
                                         const std::vector<char>& track_coordinates, int max_size);

}  // namespace raildyn
