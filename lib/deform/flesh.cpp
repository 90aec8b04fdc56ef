#include <cmath>

#include "deform/contact.h"

namespace guidesim::deform {

Flesh FleshOf(const Shape& shape, const Deformable& d) {
  Flesh f;
  CoreOf(shape, d.thickness, &f.core);
  f.thickness = d.thickness;
  f.stiffness = d.stiffness;
  f.damping = d.damping;
  return f;
}

double BoundingRadius(const Flesh& f) {
  const Core& c = f.core;
  switch (c.kind) {
    case Core::Kind::kBall: return c.radius + f.thickness;
    case Core::Kind::kCapsule: return c.half_length + c.radius + f.thickness;
    case Core::Kind::kBox: return c.half_size.norm() + f.thickness;
    case Core::Kind::kCylinder: return std::hypot(c.radius, c.half_length) + f.thickness;
  }
  return f.thickness;
}

}  // namespace guidesim::deform
