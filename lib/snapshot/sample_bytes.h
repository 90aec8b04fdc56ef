#pragma once
// The byte form of a GuideSample (docs/cache-format.md, "Frame record"), shared by the cache's
// frame records and the frame sampler's checkpoint state: little-endian, doubles as their bit
// patterns, a fixed kGuideSampleBytes per sample (the fields of an actuator the body does not
// have are written as zeros).
#include <cstddef>
#include <cstdint>

#include "core/bytes.h"
#include "snapshot/snapshot.h"

namespace guidesim {

inline constexpr std::size_t kGuideSampleBytes = 4 + 8 + 3 * 8 + 4 * 8 + 1 + 8 + 3 * 8 + 8 +
                                                 3 * 8 + 3 * 8 + 8 + 8 + 3 * 8;  // 197
// The flags byte: which actuators, which of them saturated, contact. Other bits are refused.
inline constexpr std::uint8_t kSampleHasTranslation = 1, kSampleForceSaturated = 2,
                              kSampleHasRotation = 4, kSampleTorqueSaturated = 8,
                              kSampleInContact = 16, kSampleTranslationOff = 32,
                              kSampleRotationOff = 64;

inline void PutGuideSample(ByteWriter& w, const GuideSample& s) {
  auto vec = [&](const Vec3& v) {
    w.F64(v.x());
    w.F64(v.y());
    w.F64(v.z());
  };
  w.I32(s.body);
  w.F64(s.time);
  vec(s.position);
  w.F64(s.rotation.w());
  w.F64(s.rotation.x());
  w.F64(s.rotation.y());
  w.F64(s.rotation.z());
  w.U8(static_cast<std::uint8_t>((s.has_translation ? kSampleHasTranslation : 0) |
                                 (s.force_saturated ? kSampleForceSaturated : 0) |
                                 (s.has_rotation ? kSampleHasRotation : 0) |
                                 (s.torque_saturated ? kSampleTorqueSaturated : 0) |
                                 (s.in_contact ? kSampleInContact : 0) |
                                 (s.translation_off ? kSampleTranslationOff : 0) |
                                 (s.rotation_off ? kSampleRotationOff : 0)));
  w.F64(s.target_u);
  vec(s.target);
  w.F64(s.path_dist);
  vec(s.force);
  vec(s.external_force);
  w.F64(s.target_ru);
  w.F64(s.rot_err);
  vec(s.torque);
}

// False when the bytes end inside the sample or its flags byte has unknown bits.
inline bool GetGuideSample(ByteReader& r, GuideSample* s) {
  auto vec = [&](Vec3* v) {
    double x = 0, y = 0, z = 0;
    if (!r.F64(&x) || !r.F64(&y) || !r.F64(&z)) return false;
    *v = Vec3(x, y, z);
    return true;
  };
  std::int32_t body = 0;
  double qw = 0, qx = 0, qy = 0, qz = 0;
  std::uint8_t flags = 0;
  if (!r.I32(&body) || !r.F64(&s->time) || !vec(&s->position) || !r.F64(&qw) || !r.F64(&qx) ||
      !r.F64(&qy) || !r.F64(&qz) || !r.U8(&flags) || !r.F64(&s->target_u) || !vec(&s->target) ||
      !r.F64(&s->path_dist) || !vec(&s->force) || !vec(&s->external_force) ||
      !r.F64(&s->target_ru) || !r.F64(&s->rot_err) || !vec(&s->torque)) {
    return false;
  }
  if ((flags & ~(kSampleHasTranslation | kSampleForceSaturated | kSampleHasRotation |
                 kSampleTorqueSaturated | kSampleInContact | kSampleTranslationOff |
                 kSampleRotationOff)) != 0) {
    return false;
  }
  s->body = body;
  s->rotation = Quat(qw, qx, qy, qz);
  s->has_translation = (flags & kSampleHasTranslation) != 0;
  s->force_saturated = (flags & kSampleForceSaturated) != 0;
  s->has_rotation = (flags & kSampleHasRotation) != 0;
  s->torque_saturated = (flags & kSampleTorqueSaturated) != 0;
  s->in_contact = (flags & kSampleInContact) != 0;
  s->translation_off = (flags & kSampleTranslationOff) != 0;
  s->rotation_off = (flags & kSampleRotationOff) != 0;
  return true;
}

}  // namespace guidesim
