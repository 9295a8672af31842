// TrueObstacleCheck: where a joint path moves the arm's collision model through a true object
// of a simulated scene (hidden sides included), the benchmark's judge of the planner's world
// model: the planner sees only the camera's map, the scene knows the truth.
//
// Method: each object's surface is sampled uniformly by area, one sample per spacing_m^2 (an
// arm body that enters an object crosses its surface, so a body containing no sample of it
// has entered it by less than about the spacing); the path's straight joint segments are
// stepped at step_rad of the largest joint move, and at each state every world-checked body
// (capsules and boxes, with the model's padding) is tested against the samples of the objects
// its bounds meet.
// Frames: the scene's W; the robot model's base mount X_WB must be set. The robot and collision
// models must outlive the check. Not real-time: the constructor allocates the samples;
// first_hit() allocates nothing.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "cgrasp/hal/camera/sim_scene.hpp"
#include "cgrasp/motion/collision_model.hpp"
#include "cgrasp/motion/robot_model.hpp"
#include "cgrasp/motion/trajectory.hpp"

namespace cgrasp::pipeline {

struct TrueObstacleHit {
  std::size_t segment = 0;  // between path[segment] and path[segment + 1]
  double fraction = 0.0;    // of the way along it
  std::string body;         // the collision body that met the object
  std::size_t object = 0;   // its index in the scene's objects()
};

class TrueObstacleCheck {
 public:
  // Precondition: spacing_m > 0.
  TrueObstacleCheck(const hal::sim::Scene& scene, const motion::RobotModel& robot, const motion::CollisionModel& model,
                    double spacing_m = 0.002);

  // The first state along path where a body meets an object other than ignored_object (an
  // index in objects(), or -1 for none ignored); nullopt when there is none. A path of one
  // state is checked at that state. Precondition: step_rad > 0.
  [[nodiscard]] std::optional<TrueObstacleHit> first_hit(const motion::JointPath& path, int ignored_object,
                                                         double step_rad = 0.005) const;

  [[nodiscard]] std::size_t samples() const noexcept;

 private:
  struct Object {
    hal::sim::Aabb bounds_W;
    std::vector<Eigen::Vector3f> surface_W;
  };
  [[nodiscard]] std::optional<std::size_t> object_met(const motion::JointVector& q, int ignored_object,
                                                      std::size_t& body) const;

  const motion::RobotModel& robot_;
  const motion::CollisionModel& model_;
  std::vector<Object> objects_;
};

}  // namespace cgrasp::pipeline
