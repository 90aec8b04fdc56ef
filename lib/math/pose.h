#pragma once
#include "math/types.h"

namespace guidesim {

// worldFromBody of one body at some time: what the renderer draws.
struct BodyPose {
  Vec3 position{0, 0, 0};        // world position of the body frame origin (unit: m)
  Quat rotation = Quat::Identity();
  bool visible = true;           // false before the body's spawn_time
};

}  // namespace guidesim
