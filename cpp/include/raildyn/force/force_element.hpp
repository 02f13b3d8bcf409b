#pragma once
/// @file
/// The one interface of all force elements (suspension, mounts, loads; later contact and track).
///
/// An element acts on markers (points on bodies, modal interface nodes, ground). It reads the
/// kinematics of its own markers and of its own internal states, and writes one wrench per marker
/// (the force and moment it applies *to* that marker), its named outputs (for sensors), and the
/// time derivatives of its internal states. The framework maps wrenches to generalised forces,
/// f_B += J_P^T w_P, so an element never sees a body type nor a state index.
///
/// Energy: CalcPotentialEnergy() is the energy stored in the conservative part; CalcPower() is
/// the power of the non-conservative part delivered to the system (negative when dissipating,
/// positive for an external load doing work), so that T + V - \int P dt is conserved.
#include <memory>
#include <string>
#include <vector>

#include "raildyn/model/handles.hpp"
#include "raildyn/model/types.hpp"

namespace raildyn {

/// What an element reads: the time, its markers' kinematics and its internal states.
class TravelProfile;

struct ElementInput {
  double time = 0.0;
  const MarkerKinematics* markers = nullptr;  // one per marker of the element, in element order
  const double* internal_states = nullptr;    // num_internal_states()
  const TravelProfile* travel = nullptr;      // the model's travel (never null inside a model)
  double irregularity_scale = 1.0;            // scales the track irregularity (Workspace::irregularity_scale)
};

/// What an element says about the start of a static solve (integrate/equilibrium.hpp).
struct StaticStart {
  /// A unilateral support (a wheel on its rail) is closed (carries load) or open (lifted);
  /// other elements are not supports.
  enum class Support { kNone, kClosed, kOpen };
  Support support = Support::kNone;
  /// Non-empty: the start is outside the range where the element is defined (e.g. a lateral
  /// shift beyond a contact table): what is wrong and how to start instead.
  std::string refused;
  /// For an open support: how far it is open and how to close it (e.g. the wheel's height
  /// above the rail and where the rail is).
  std::string open;
  /// Non-empty: the element is at the edge of its range (a wheelset at its contact table's end,
  /// where a static solve's steps stop: flange climbing, or too narrow a table).
  std::string at_edge;
};

/// The tangent stiffness and damping of an element's wrench on one of its markers against that
/// marker's own motion u (x, y, z, roll, pitch, yaw), diagonal in its axes: dw = -sum_a d_a
/// (stiffness_a d_a^T du + damping_a d_a^T du'). The translational axes are the rows n_a of `axes`
/// (unit vectors in the marker's axes; the identity by default, a contact's normal as its z) and
/// act at the point `offset` from the marker (zero: at the marker), so d_a = [n_a; offset x n_a]
/// (a force along n_a there, and the moment it makes; a rotation theta moves that point by
/// theta x offset); a rotational axis is d_a = e_a. For a two-marker element the tangent is in the relative
/// motion of marker 1 against marker 0, d_a^T (u_1 - u_0) on each marker's own d_a: an element
/// that gives it on both markers (a spring-damper, the point contacts, the wheel-rail contact)
/// lets imex_newmark take both sides of a contact on a flexible rail implicitly, the rail's and
/// the wheel's (imex_newmark.hpp); given on the rail's marker only, the rail side. Optional (zero:
/// not given); any non-negative values keep that scheme consistent; the element's own tangent
/// keeps it stable.
struct MarkerStiffness {
  Vector6 stiffness = Vector6::Zero();  // [N/m, N m/rad]
  Vector6 damping = Vector6::Zero();    // [N s/m, N m s/rad]
  Vector3 offset = Vector3::Zero();     // [m] where the translational axes act
  Matrix3 axes = Matrix3::Identity();   // the translational axes' directions, by rows
  // A power law along an axis (a Hertz contact: exponent 1.5), for an integrator that solves the
  // force implicitly beyond its tangent: F(xi) = coefficient max(xi, 0)^exponent for the approach
  // xi = approach + the change of (x_1 - x_0) . axis (marker 1's motion less marker 0's), where
  // `approach` is xi at the state (negative: open, a gap). An element gives the axis, its offset,
  // approach and coefficient open or closed, so that a contact can close within a step; the
  // tangent `stiffness` is F'(approach) (zero when open). Exponent 0: no power law.
  Vector6 approach = Vector6::Zero();     // [m, rad]
  Vector6 coefficient = Vector6::Zero();  // [N / m^exponent]
  Vector6 exponent = Vector6::Zero();
};

/// Where an element writes.
struct ElementOutput {
  Vector6* wrenches = nullptr;                  // one per marker of the element
  double* outputs = nullptr;                    // num_outputs()
  double* internal_state_derivatives = nullptr; // num_internal_states()
  MarkerStiffness* stiffness = nullptr;         // one per marker, zeroed by the caller; may stay zero
};

class ForceElement {
 public:
  virtual ~ForceElement() = default;
  ForceElement(const ForceElement&) = delete;
  ForceElement& operator=(const ForceElement&) = delete;

  const std::string& name() const { return name_; }
  /// The kind in an engineer's words, e.g. "spring-damper"; used in messages.
  virtual std::string kind() const = 0;
  const std::vector<MarkerIndex>& markers() const { return markers_; }
  int num_internal_states() const { return static_cast<int>(internal_state_names_.size()); }
  const std::vector<std::string>& internal_state_names() const { return internal_state_names_; }
  int num_outputs() const { return static_cast<int>(output_names_.size()); }
  const std::vector<std::string>& output_names() const { return output_names_; }
  const std::vector<std::string>& output_units() const { return output_units_; }

  /// Computes wrenches, outputs and internal state derivatives. The caller zeroes the wrenches
  /// (the pipeline clears all of them at once); an element adds to or sets its own.
  void CalcForces(const ElementInput& in, const ElementOutput& out) const { DoCalcForces(in, out); }
  double CalcPotentialEnergy(const ElementInput& in) const { return DoCalcPotentialEnergy(in); }
  double CalcPower(const ElementInput& in) const { return DoCalcPower(in); }
  /// The largest fraction lambda in [0, 1] of the straight path from the kinematics `from` to
  /// `to` (same time, same internal states) along which the element stays inside the range
  /// where it is defined (a wheel-rail contact: inside its contact table). Static solvers bound
  /// their steps with it. The default is 1 (no limit).
  double CalcStepLimit(const ElementInput& from, const ElementInput& to) const { return DoCalcStepLimit(from, to); }
  /// The element's word on a static solve starting at `in` (default: not a support, no objection).
  StaticStart CheckStaticStart(const ElementInput& in) const { return DoCheckStaticStart(in); }
  /// Internal states at which the element is in equilibrium for the given kinematics (used to
  /// initialise states consistently). The default is zero.
  virtual void CalcEquilibriumInternalStates(const ElementInput& in, double* states) const;
  /// True for an element that travels with the model's travel (a wheel-rail contact): it reads
  /// ElementInput::travel, and ModelBuilder::Finalize requires a travel speed > 0.
  virtual bool travels() const { return false; }
  /// The constant speed a travelling element was given [m/s], checked against the model's travel
  /// by Finalize; 0: none given (it takes the model's).
  virtual double given_speed() const { return 0.0; }

 protected:
  ForceElement(std::string name, std::vector<MarkerIndex> markers,
               std::vector<std::string> output_names, std::vector<std::string> output_units,
               std::vector<std::string> internal_state_names = {});
  virtual void DoCalcForces(const ElementInput& in, const ElementOutput& out) const = 0;
  virtual double DoCalcPotentialEnergy(const ElementInput& in) const { return 0.0; }
  virtual double DoCalcPower(const ElementInput& in) const = 0;
  virtual double DoCalcStepLimit(const ElementInput&, const ElementInput&) const { return 1.0; }
  virtual StaticStart DoCheckStaticStart(const ElementInput&) const { return {}; }
  /// Throws ModelError naming this element, `field`, `value` and `expected`.
  [[noreturn]] void ThrowInvalid(const std::string& field, double value,
                                 const std::string& expected) const;
  void RequireNonNegative(const std::string& field, const Vector3& values) const;

 private:
  std::string name_;
  std::vector<MarkerIndex> markers_;
  std::vector<std::string> output_names_;
  std::vector<std::string> output_units_;
  std::vector<std::string> internal_state_names_;
};

}  // namespace raildyn
