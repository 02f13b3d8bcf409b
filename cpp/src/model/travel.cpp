#include "raildyn/model/travel.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "raildyn/model/errors.hpp"

namespace raildyn {

namespace {
[[noreturn]] void Invalid(const std::string& field, double value, const std::string& expected) {
  throw ModelError(InvalidField("travel", "speed profile", field, FormatNumber(value), expected));
}
}  // namespace

TravelProfile::TravelProfile(std::vector<double> distance, std::vector<double> speed)
    : s_(std::move(distance)), v_(std::move(speed)) {
  const size_t n = s_.size();
  if (n < 2 || n > static_cast<size_t>(kMaxPoints))
    Invalid("distance", static_cast<double>(n), "2 to " + std::to_string(kMaxPoints) + " points");
  if (v_.size() != n) Invalid("speed", static_cast<double>(v_.size()), std::to_string(n) + " speeds, one per distance");
  if (s_[0] != 0.0) Invalid("distance[0]", s_[0], "0 m (the profile starts where the run starts)");
  for (size_t k = 0; k < n; ++k) {
    if (!(std::isfinite(v_[k]) && v_[k] > 0.0)) Invalid("speed[" + std::to_string(k) + "]", v_[k], "a speed > 0 m/s");
    if (k > 0 && !(std::isfinite(s_[k]) && s_[k] > s_[k - 1]))
      Invalid("distance[" + std::to_string(k) + "]", s_[k],
              "> distance[" + std::to_string(k - 1) + "] = " + FormatNumber(s_[k - 1]) + " m (strictly increasing)");
  }
  t_.assign(n, 0.0);
  g_.assign(n, 0.0);  // g_[k]: the slope dV/ds on segment k (the last: 0, the speed holds)
  for (size_t k = 0; k + 1 < n; ++k) {
    g_[k] = (v_[k + 1] - v_[k]) / (s_[k + 1] - s_[k]);
    t_[k + 1] = t_[k] + (g_[k] == 0.0 ? (s_[k + 1] - s_[k]) / v_[k] : std::log(v_[k + 1] / v_[k]) / g_[k]);
  }
}

TravelProfile::TravelProfile(double speed) : s_{0.0}, v_{speed}, t_{0.0}, g_{0.0}, constant_(true) {
  if (!std::isfinite(speed)) Invalid("speed", speed, "a finite speed in m/s");
}

size_t TravelProfile::Segment(double t) const {
  if (t <= 0.0) return 0;
  const auto upper = std::upper_bound(t_.begin(), t_.end(), t);
  return static_cast<size_t>(upper - t_.begin()) - 1;
}

double TravelProfile::Speed(double t) const {
  if (constant_ || t <= 0.0) return v_[0];
  const size_t k = Segment(t);
  return g_[k] == 0.0 ? v_[k] : v_[k] * std::exp(g_[k] * (t - t_[k]));
}

double TravelProfile::Distance(double t) const {
  if (constant_ || t <= 0.0) return v_[0] * t;
  const size_t k = Segment(t);
  return g_[k] == 0.0 ? s_[k] + v_[k] * (t - t_[k]) : s_[k] + (Speed(t) - v_[k]) / g_[k];
}

double TravelProfile::Acceleration(double t) const {
  if (constant_ || t < 0.0) return 0.0;
  return g_[Segment(t)] * Speed(t);
}

double TravelProfile::TimeAt(double s) const {
  if (constant_ && v_[0] == 0.0) return s == 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
  if (constant_ || s <= 0.0) return s / v_[0];
  const auto upper = std::upper_bound(s_.begin(), s_.end(), s);
  const size_t k = static_cast<size_t>(upper - s_.begin()) - 1;
  if (g_[k] == 0.0) return t_[k] + (s - s_[k]) / v_[k];
  return t_[k] + std::log((v_[k] + g_[k] * (s - s_[k])) / v_[k]) / g_[k];
}

}  // namespace raildyn
