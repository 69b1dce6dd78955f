#include "holdfast/execute/scene_builders.hpp"

#include <stdexcept>
#include <string>

namespace holdfast {
namespace {

PlacedBox placed_box(const PlacedShape& shape, const std::string& owner) {
  const auto* box = std::get_if<BoxShape>(&shape.shape);
  if (box == nullptr) {
    throw std::invalid_argument("physics scene: " + owner + "/" + shape.name +
                                ": only box shapes take part in contact");
  }
  PlacedBox b;
  b.name = shape.name;
  b.T_frame_box = shape.T_parent_shape;
  b.size_m = box->size_m;
  return b;
}

FrictionCoefficients friction_of(const Material& m, double dynamic_over_static) {
  if (!(dynamic_over_static > 0.0) || dynamic_over_static > 1.0) {
    throw std::invalid_argument("physics scene: dynamic_over_static = " +
                                std::to_string(dynamic_over_static) + ": must be in (0, 1]");
  }
  return {m.mu, dynamic_over_static * m.mu};
}

}  // namespace

PhysicsObject physics_object_from(const ObjectModel& object, const Pose& T_world_object,
                                  double dynamic_over_static) {
  PhysicsObject o;
  o.name = object.name();
  for (const PlacedShape& s : object.boxes()) o.boxes.push_back(placed_box(s, object.name()));
  o.mass_kg = object.mass_kg();
  o.com_object_m = object.com_object_m();
  o.inertia_com_kg_m2 = object.inertia_com_object_kgm2();
  o.friction = friction_of(object.material(), dynamic_over_static);
  o.T_world_object = T_world_object;
  return o;
}

std::vector<PhysicsSupport> physics_supports_from(const EnvironmentModel& environment,
                                                  double dynamic_over_static) {
  std::vector<PhysicsSupport> supports;
  for (const Structure& structure : environment.structures()) {
    for (const PlacedShape& s : structure.boxes) {
      PhysicsSupport support;
      support.box = placed_box(s, structure.name);
      support.box.name = structure.name + "/" + s.name;
      support.friction = friction_of(structure.material, dynamic_over_static);
      supports.push_back(support);
    }
  }
  return supports;
}

PhysicsScene physics_scene_from(const ObjectModel& object, const Pose& T_world_object,
                                const EnvironmentModel& environment, double dynamic_over_static) {
  PhysicsScene scene;
  scene.object = physics_object_from(object, T_world_object, dynamic_over_static);
  scene.supports = physics_supports_from(environment, dynamic_over_static);
  scene.gravity_world_mps2 = environment.gravity_world_m_s2();
  return scene;
}

}  // namespace holdfast
