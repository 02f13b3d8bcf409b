#pragma once
/// @file
/// The vehicle's travel along the track: one per model (ModelBuilder::SetSpeed or SetTravel; else
/// the speed given to its moving markers and wheel-rail contacts, which must agree), read by every
/// moving marker and contact, so that creepages and rail points cannot disagree on the speed.
///
/// A constant speed V: s(t) = V t, a = 0. A speed profile over distance: V(s) piecewise linear
/// between the table's points, integrated in time exactly.
///
///   ds/dt = V(s);  on a segment with V = V_k + g (s - s_k), g = (V_k+1 - V_k) / (s_k+1 - s_k):
///   V(t) = V_k exp(g (t - t_k)),  s(t) = s_k + (V(t) - V_k) / g,  a(t) = dV/dt = g V(t)
///   (g = 0: s = s_k + V_k (t - t_k), a = 0); t_k+1 - t_k = ln(V_k+1 / V_k) / g.
///   Beyond the last point the speed holds (a = 0); s(0) = 0.
///
/// Moving markers then sit at x0 + s(t) (instead of x0 + speed t) and the wheel-rail contacts use
/// V(t) and s(t); bodies in the travelling frame (a vehicle's) feel the frame's inertia -m a(t) in
/// x, and a rolling body (a wheelset) of radius r also -I_yy a(t) / r about its axle. Speeds
/// > 0 m/s, distances strictly increasing from 0, 2 to kMaxPoints points; errors name the field.
#include <string>
#include <vector>

namespace raildyn {

class TravelProfile {
 public:
  static constexpr int kMaxPoints = 100000;

  TravelProfile(std::vector<double> distance, std::vector<double> speed);
  /// A constant speed [m/s] (finite; 0: nothing moves).
  explicit TravelProfile(double speed);
  bool constant() const { return constant_; }
  double initial_speed() const { return v_[0]; }

  double Distance(double t) const;      ///< s(t) [m]
  double Speed(double t) const;         ///< V(t) [m/s]
  double Acceleration(double t) const;  ///< a(t) [m/s^2]
  double TimeAt(double s) const;        ///< t(s) [s], s >= 0 (beyond the table at the last speed)
  const std::vector<double>& distance() const { return s_; }
  const std::vector<double>& speed() const { return v_; }

 private:
  size_t Segment(double t) const;
  std::vector<double> s_, v_, t_, g_;
  bool constant_ = false;
};

}  // namespace raildyn
