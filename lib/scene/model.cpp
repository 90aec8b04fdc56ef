#include "scene/model.h"

#include <cmath>

namespace guidesim {

int Model::FrameCount() const {
  // The small epsilon keeps e.g. 0.7 s * 30 fps at 21, not 20.999...
  return static_cast<int>(std::floor(duration * fps + 1e-9)) + 1;
}

int Model::FindBody(const std::string& body_name) const {
  for (size_t i = 0; i < bodies.size(); ++i) {
    if (bodies[i].name == body_name) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace guidesim
