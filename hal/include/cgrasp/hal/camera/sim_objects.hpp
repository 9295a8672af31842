// The objects of simulated scenes: primitive and composite kinds built from sim::Shape parts.
//
// Frames: O is the object frame, origin at the centre of the object's footprint on the table
// top, z up; every part is placed in W through X_WO. Sizes: width_m is the horizontal size a
// gripper closes across (cylinder, bottle and mug body diameter, box short side, sphere and
// wine-glass bowl diameter, drill body thickness), height_m the height above the table
// (a sphere's is its diameter). A mug's handle and a box's long side come on top of width_m.
// Real-time safety: building allocates (init only).
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include "cgrasp/hal/camera/sim_shapes.hpp"
#include "cgrasp/lib/frames.hpp"
#include "cgrasp/lib/result.hpp"

namespace cgrasp::hal::sim {

enum class ObjectKind { kCylinder, kBox, kSphere, kBottle, kMug, kWineGlass, kDrill };

inline constexpr ObjectKind kAllObjectKinds[] = {ObjectKind::kCylinder, ObjectKind::kBox, ObjectKind::kSphere,
                                                 ObjectKind::kBottle,   ObjectKind::kMug, ObjectKind::kWineGlass,
                                                 ObjectKind::kDrill};

// "cylinder", "box", "sphere", "bottle", "mug", "wine_glass", "drill".
[[nodiscard]] std::string_view to_string(ObjectKind kind) noexcept;
// The inverse of to_string; kNotFound lists the valid names.
[[nodiscard]] lib::Result<ObjectKind> parse_object_kind(std::string_view name) noexcept;

// Ground truth of the object in a scene.
struct ObjectTruth {
  ObjectKind kind = ObjectKind::kCylinder;
  lib::Isometry3 X_WO = lib::Isometry3::Identity();
  double width_m = 0.06;
  double depth_m = 0.06;  // box: the long horizontal side (>= width_m); others: equal to width_m
  double height_m = 0.12;
};

// The object's solid parts in W; their union is the true object (hidden side included).
// kInvalidArgument unless sizes are finite and positive and X_WO is finite.
[[nodiscard]] lib::Result<std::vector<PlacedShape>> build_object_parts(const ObjectTruth& truth);

}  // namespace cgrasp::hal::sim
