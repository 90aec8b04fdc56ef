#pragma once
// Shared helpers of the cache tests: snapshots with awkward doubles, bit-for-bit comparison.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <limits>
#include <string>

#include "cache/cache.h"
#include "snapshot/snapshot.h"

namespace guidesim::test {

inline std::uint64_t Bits(double d) { return std::bit_cast<std::uint64_t>(d); }

// Every double of a snapshot and every other field, in order, as text of bit patterns: two
// snapshots are the same bit for bit when their dumps are equal (and the dump shows where not).
inline std::string Dump(const FrameSnapshot& s) {
  std::string d;
  auto f = [&](double v) { d += std::to_string(Bits(v)) + ' '; };
  auto v3 = [&](const Vec3& v) {
    f(v.x());
    f(v.y());
    f(v.z());
  };
  auto i = [&](long long n) { d += std::to_string(n) + ' '; };
  i(s.frame);
  f(s.time);
  d += "\nposes ";
  i(static_cast<long long>(s.poses.size()));
  for (const BodyPose& p : s.poses) {
    v3(p.position);
    f(p.rotation.w());
    f(p.rotation.x());
    f(p.rotation.y());
    f(p.rotation.z());
    i(p.visible);
  }
  d += "\nguides ";
  i(static_cast<long long>(s.guides.size()));
  for (const GuideMark& g : s.guides) {
    i(g.body);
    i(g.active);
    v3(g.target);
    v3(g.force);
    i(static_cast<long long>(g.trail.size()));
    for (const Vec3& t : g.trail) v3(t);
  }
  d += "\ncontacts ";
  i(static_cast<long long>(s.contacts.size()));
  for (const ContactMark& c : s.contacts) {
    v3(c.point);
    v3(c.normal);
    i(c.body_a);
    i(c.body_b);
  }
  d += "\nmeshes ";
  i(static_cast<long long>(s.meshes.size()));
  for (const BodyMesh& m : s.meshes) {
    i(m.body);
    i(static_cast<long long>(m.mesh.vertices.size()));
    for (const Vec3& v : m.mesh.vertices) v3(v);
    i(static_cast<long long>(m.mesh.triangles.size()));
    for (const auto& t : m.mesh.triangles) {
      i(t[0]);
      i(t[1]);
      i(t[2]);
    }
  }
  d += "\nsamples ";
  i(static_cast<long long>(s.samples.size()));
  for (const GuideSample& g : s.samples) {
    i(g.body);
    f(g.time);
    v3(g.position);
    f(g.rotation.w());
    f(g.rotation.x());
    f(g.rotation.y());
    f(g.rotation.z());
    i(g.has_translation);
    f(g.target_u);
    v3(g.target);
    f(g.path_dist);
    v3(g.force);
    i(g.force_saturated);
    v3(g.external_force);
    i(g.has_rotation);
    f(g.target_ru);
    f(g.rot_err);
    v3(g.torque);
    i(g.torque_saturated);
    i(g.in_contact);
  }
  return d;
}

// A quiet NaN with a payload, a signalling NaN, -0.0, infinities, a denormal: the doubles a
// careless codec changes.
inline double QuietNaN(std::uint64_t payload) {
  return std::bit_cast<double>(std::uint64_t{0x7ff8000000000000} | (payload & 0x7ffffffffffff));
}
inline double SignallingNaN(std::uint64_t payload) {
  return std::bit_cast<double>(std::uint64_t{0xfff0000000000000} |
                               ((payload & 0x3ffffffffffff) | 1));
}

// A deterministic snapshot of frame `frame` for `bodies` bodies (>= 2): every kind of mark,
// a per-frame mesh whose vertices move with the frame, and odd doubles.
inline FrameSnapshot MakeSnapshot(std::int64_t frame, int bodies, bool odd_doubles = true) {
  FrameSnapshot s;
  s.frame = frame;
  s.time = static_cast<double>(frame) / 30.0;
  for (int b = 0; b < bodies; ++b) {
    BodyPose p;
    p.position = Vec3(0.1 * b + 0.01 * static_cast<double>(frame), 1.0 / 3.0, -2.5 * b);
    p.rotation = Quat(std::cos(0.1 * static_cast<double>(frame)), 0,
                      std::sin(0.1 * static_cast<double>(frame)), 0);
    p.visible = (b + frame) % 3 != 0;
    s.poses.push_back(p);
  }
  if (odd_doubles) {
    s.poses[0].position = Vec3(-0.0, QuietNaN(0x1234 + static_cast<std::uint64_t>(frame)),
                               std::numeric_limits<double>::infinity());
    s.poses[1].rotation =
        Quat(SignallingNaN(0xbeef), -0.0, std::numeric_limits<double>::denorm_min(),
             -std::numeric_limits<double>::infinity());
  }
  GuideMark g;
  g.body = 1;
  g.active = frame > 0;
  g.target = Vec3(1, 2, 3 + static_cast<double>(frame));
  g.force = Vec3(-0.0, 0.5, 1e-300);
  for (std::int64_t k = 0; k <= frame % 4; ++k)
    g.trail.push_back(Vec3(static_cast<double>(k), 0.25, -1));
  s.guides.push_back(g);
  s.contacts.push_back({Vec3(0, 0, 0), Vec3(0, 1, 0), 0, 1});
  s.contacts.push_back({Vec3(0.5, -0.0, 7), Vec3(0, 0, -1), bodies - 1, 0});
  // Two timesteps of samples of body 1 (both actuators, the second saturated) and one of
  // body 0 (translation only).
  for (int k = 0; k < 2; ++k) {
    GuideSample a;
    a.body = 0;
    a.time = s.time - 0.02 * (1 - k);
    a.position = Vec3(0.25 * k, -0.0, 1e-310);
    a.rotation = Quat(0.6, 0, 0.8, 0);
    a.has_translation = true;
    a.target_u = 0.125 * static_cast<double>(frame + k);
    a.target = Vec3(1, 2, 3);
    a.path_dist = 0.03;
    a.force = Vec3(-1, 0, 2);
    a.force_saturated = k == 1;
    a.external_force = Vec3(0, -9.81, 0);
    if (k == 1) s.samples.push_back(a);
    GuideSample b = a;
    b.body = 1;
    b.has_rotation = true;
    b.target_ru = 0.5;
    b.rot_err = odd_doubles ? QuietNaN(7) : 0.1;
    b.torque = Vec3(0, 0.5, -0.0);
    b.torque_saturated = k == 0;
    b.in_contact = k == 1;
    s.samples.push_back(b);
  }
  BodyMesh m;
  m.body = bodies - 1;
  m.mesh.vertices = {Vec3(0, 0, 0), Vec3(1 + 0.1 * static_cast<double>(frame), 0, 0), Vec3(0, 1, 0),
                     Vec3(0, 0, 1)};
  m.mesh.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  s.meshes.push_back(m);
  return s;
}

inline CacheIdentity MakeIdentity(std::int64_t frames = 7, std::int64_t bodies = 3) {
  CacheIdentity id;
  id.build_id = "guidesim 0.1.0 test";
  id.scene_hash = 0x0123456789abcdefULL;
  id.fps = 30;
  id.frame_count = frames;
  id.body_count = bodies;
  return id;
}

// The fake State payload of a checkpoint before frame `next`.
inline std::string FakeState(std::int64_t next) {
  std::string s = "state before frame " + std::to_string(next) + ":";
  for (int k = 0; k < 40; ++k) s.push_back(static_cast<char>((next * 31 + k * 7) & 0xff));
  return s;
}

}  // namespace guidesim::test
