#pragma once
/// @file
/// Builds a Model from named bodies, markers and force elements; Finalize() validates, computes
/// the per-component state offsets and freezes the result.
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "raildyn/model/model.hpp"

namespace raildyn {

class ModelBuilder {
 public:
  /// gravity: acceleration along +z (downward) [m/s^2]; 0 switches gravity off.
  explicit ModelBuilder(double gravity = 9.81);

  BodyIndex AddBody(Body body);
  StructureIndex AddStructure(Structure structure);
  /// A marker at a node of a structure (a rail node, a slab node).
  MarkerIndex AddStructureNodeMarker(const std::string& name, StructureIndex structure, const std::string& node);
  /// A marker rigidly attached to a body, `offset` from its centre of gravity [m].
  MarkerIndex AddMarker(const std::string& name, BodyIndex body, const Vector3& offset);
  /// A marker at an interface node of a modal body.
  MarkerIndex AddNodeMarker(const std::string& name, BodyIndex body, const std::string& node);
  /// A marker moving along a structure's beam line with the model's travel: x(t) = x0 + s(t).
  MarkerIndex AddMovingMarker(const std::string& name, StructureIndex structure, double x0);
  /// The same, given a constant `speed` [m/s]: it must agree with the model's travel (Finalize).
  MarkerIndex AddMovingMarker(const std::string& name, StructureIndex structure, double x0, double speed);
  /// A marker fixed to the track-following ground frame at `position` [m].
  MarkerIndex AddGroundMarker(const std::string& name, const Vector3& position);
  ForceElementIndex AddForceElement(std::shared_ptr<const ForceElement> element);
  /// The model's one travel (travel.hpp) at a constant speed [m/s]. Set at most once (SetSpeed or
  /// SetTravel); without either, the speed given to the moving markers and contacts is the travel.
  void SetSpeed(double speed);
  /// The vehicle's speed profile over distance (travel.hpp), and the bodies in the travelling
  /// frame with, for rolling ones (wheelsets), their rolling radius (0: not rolling) [m].
  void SetTravel(TravelProfile travel, std::vector<std::pair<BodyIndex, double>> bodies);

  const Body& body(BodyIndex index) const { return bodies_.at(index.value()); }
  int num_bodies() const { return static_cast<int>(bodies_.size()); }
  int num_markers() const { return static_cast<int>(markers_.size()); }

  /// Validates and returns the immutable model. The builder can be finalized once. Every speed
  /// given to a moving marker or a travelling element (a wheel-rail contact) must equal the
  /// model's travel speed at the start (relative 1e-12), else a ModelError names both and both
  /// speeds; a travelling element needs a travel speed > 0.
  std::shared_ptr<const Model> Finalize();

 private:
  /// Finalize's last stage: the linear spring-dampers into Model::linear_forces().
  static void AssembleLinearForces(Model& m);
  void RequireOpen() const;
  void RequireUniqueName(const std::string& kind, const std::string& name) const;
  void RequireBody(const std::string& marker, BodyIndex body) const;
  const Structure& RequireStructure(const std::string& marker, StructureIndex structure) const;
  MarkerIndex PushMarker(Marker marker);
  double gravity_;
  bool finalized_ = false;
  std::vector<Body> bodies_;
  std::vector<Structure> structures_;
  std::vector<Marker> markers_;
  std::vector<MovingMarker> moving_markers_;
  std::vector<std::shared_ptr<const ForceElement>> elements_;
  /// The travel's one source: a moving marker or element given a speed, SetSpeed or SetTravel.
  void ResolveTravel();
  std::optional<TravelProfile> travel_;
  std::string travel_source_;  // "ModelBuilder::SetSpeed", "ModelBuilder::SetTravel"
  std::vector<std::pair<BodyIndex, double>> travelling_bodies_;
  std::vector<std::pair<std::string, double>> given_speeds_;  // moving markers given a speed: who, speed
  std::unordered_map<std::string, std::string> kind_by_name_;  // every name used, and its kind
};

}  // namespace raildyn
