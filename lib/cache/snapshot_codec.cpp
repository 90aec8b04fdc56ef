#include "cache/snapshot_codec.h"

#include <limits>

#include "cache/crc32.h"
#include "snapshot/sample_bytes.h"

namespace guidesim {
namespace {

using cache_detail::ByteReader;
using cache_detail::ByteWriter;

// Encoded sizes (bytes) of the fixed parts, for the count checks of the decoder.
constexpr std::size_t kVec3Bytes = 3 * 8;
constexpr std::size_t kPoseBytes = kVec3Bytes + 4 * 8 + 1;
constexpr std::size_t kGuideMinBytes = 4 + 1 + 2 * kVec3Bytes + 4;
constexpr std::size_t kContactBytes = 2 * kVec3Bytes + 2 * 4;
constexpr std::size_t kMeshMinBytes = 4 + 4 + 4;
constexpr std::size_t kTriangleBytes = 3 * 4;
constexpr std::uint64_t kMaxCount = std::numeric_limits<std::uint32_t>::max();

void PutVec3(ByteWriter& w, const Vec3& v) {
  w.F64(v.x());
  w.F64(v.y());
  w.F64(v.z());
}

bool GetVec3(ByteReader& r, Vec3* v) {
  double x = 0, y = 0, z = 0;
  if (!r.F64(&x) || !r.F64(&y) || !r.F64(&z)) return false;
  *v = Vec3(x, y, z);
  return true;
}

// Reads a u32 count of elements of at least `min_bytes` each and checks that they can fit
// in the bytes left, so that a hostile count never allocates more than the payload holds.
Status GetCount(ByteReader& r, const char* what, std::size_t min_bytes, std::uint32_t* n) {
  if (!r.U32(n)) return Status::Error(std::string("it ends before the ") + what + " count");
  if (static_cast<std::uint64_t>(*n) * min_bytes > r.remaining()) {
    return Status::Error(std::string("the ") + what + " count is " + std::to_string(*n) +
                         ", more than the " + std::to_string(r.remaining()) +
                         " bytes left in the record can hold");
  }
  return OkStatus();
}

Status Ends(const char* what) { return Status::Error(std::string("it ends inside ") + what); }

}  // namespace

Status ValidateSnapshot(const FrameSnapshot& s, std::int64_t body_count) {
  if (static_cast<std::int64_t>(s.poses.size()) != body_count) {
    return Status::Error("the snapshot has " + std::to_string(s.poses.size()) +
                         " poses, the cache has " + std::to_string(body_count) + " bodies");
  }
  auto check_body = [&](const char* what, std::size_t i, int body, int previous) -> Status {
    if (body < 0 || body >= body_count) {
      return Status::Error(std::string(what) + " " + std::to_string(i) + " names body " +
                           std::to_string(body) + ", outside the " + std::to_string(body_count) +
                           " bodies");
    }
    if (body <= previous) {
      return Status::Error(std::string(what) + " " + std::to_string(i) + " names body " +
                           std::to_string(body) + ", not after body " + std::to_string(previous) +
                           " (they are in body order, once each)");
    }
    return OkStatus();
  };
  if (s.guides.size() > static_cast<std::size_t>(body_count) ||
      s.meshes.size() > static_cast<std::size_t>(body_count)) {
    return Status::Error("the snapshot has more guides or meshes than the " +
                         std::to_string(body_count) + " bodies");
  }
  int previous = -1;
  for (std::size_t i = 0; i < s.guides.size(); ++i) {
    if (Status st = check_body("guide", i, s.guides[i].body, previous); !st.ok()) return st;
    previous = s.guides[i].body;
    if (s.guides[i].trail.size() > kMaxCount) {
      return Status::Error("guide " + std::to_string(i) + " has a trail of " +
                           std::to_string(s.guides[i].trail.size()) + " points, past 2^32 - 1");
    }
  }
  if (s.contacts.size() > kMaxCount) {
    return Status::Error("the snapshot has " + std::to_string(s.contacts.size()) +
                         " contacts, past 2^32 - 1");
  }
  for (std::size_t i = 0; i < s.contacts.size(); ++i) {
    const ContactMark& c = s.contacts[i];
    if (c.body_a < 0 || c.body_a >= body_count || c.body_b < 0 || c.body_b >= body_count ||
        c.body_a == c.body_b) {
      return Status::Error("contact " + std::to_string(i) + " names bodies " +
                           std::to_string(c.body_a) + " and " + std::to_string(c.body_b) +
                           ", not two of the " + std::to_string(body_count) + " bodies");
    }
  }
  if (s.samples.size() > kMaxCount) {
    return Status::Error("the snapshot has " + std::to_string(s.samples.size()) +
                         " guidance samples, past 2^32 - 1");
  }
  for (std::size_t i = 0; i < s.samples.size(); ++i) {
    const GuideSample& g = s.samples[i];
    if (g.body < 0 || g.body >= body_count) {
      return Status::Error("guidance sample " + std::to_string(i) + " names body " +
                           std::to_string(g.body) + ", outside the " +
                           std::to_string(body_count) + " bodies");
    }
    // Time order, then body order (NaN times are refused too).
    if (i > 0) {
      const GuideSample& p = s.samples[i - 1];
      if (!(g.time >= p.time) || (g.time == p.time && g.body <= p.body)) {
        return Status::Error("guidance sample " + std::to_string(i) +
                             " is not after the one before it (time, then body order)");
      }
    } else if (!(g.time == g.time)) {
      return Status::Error("guidance sample 0 has no time (NaN)");
    }
  }
  previous = -1;
  for (std::size_t i = 0; i < s.meshes.size(); ++i) {
    const BodyMesh& m = s.meshes[i];
    if (Status st = check_body("mesh", i, m.body, previous); !st.ok()) return st;
    previous = m.body;
    const std::size_t nv = m.mesh.vertices.size();
    if (nv > kMaxCount || m.mesh.triangles.size() > kMaxCount) {
      return Status::Error("mesh " + std::to_string(i) +
                           " has more than 2^32 - 1 vertices or triangles");
    }
    for (std::size_t t = 0; t < m.mesh.triangles.size(); ++t) {
      for (int k : m.mesh.triangles[t]) {
        if (k < 0 || static_cast<std::size_t>(k) >= nv) {
          return Status::Error("mesh " + std::to_string(i) + " triangle " + std::to_string(t) +
                               " has vertex index " + std::to_string(k) + ", outside its " +
                               std::to_string(nv) + " vertices");
        }
      }
    }
  }
  return OkStatus();
}

void EncodeSnapshot(const FrameSnapshot& s, std::string* out) {
  ByteWriter w(out);
  w.I64(s.frame);
  w.F64(s.time);
  w.U32(static_cast<std::uint32_t>(s.poses.size()));
  for (const BodyPose& p : s.poses) {
    PutVec3(w, p.position);
    w.F64(p.rotation.w());
    w.F64(p.rotation.x());
    w.F64(p.rotation.y());
    w.F64(p.rotation.z());
    w.U8(p.visible ? 1 : 0);
  }
  w.U32(static_cast<std::uint32_t>(s.guides.size()));
  for (const GuideMark& g : s.guides) {
    w.I32(g.body);
    w.U8(g.active ? 1 : 0);
    PutVec3(w, g.target);
    PutVec3(w, g.force);
    w.U32(static_cast<std::uint32_t>(g.trail.size()));
    for (const Vec3& v : g.trail) PutVec3(w, v);
  }
  w.U32(static_cast<std::uint32_t>(s.contacts.size()));
  for (const ContactMark& c : s.contacts) {
    PutVec3(w, c.point);
    PutVec3(w, c.normal);
    w.I32(c.body_a);
    w.I32(c.body_b);
  }
  w.U32(static_cast<std::uint32_t>(s.meshes.size()));
  for (const BodyMesh& m : s.meshes) {
    w.I32(m.body);
    w.U32(static_cast<std::uint32_t>(m.mesh.vertices.size()));
    for (const Vec3& v : m.mesh.vertices) PutVec3(w, v);
    w.U32(static_cast<std::uint32_t>(m.mesh.triangles.size()));
    for (const auto& t : m.mesh.triangles) {
      for (int k : t) w.I32(k);
    }
  }
  w.U32(static_cast<std::uint32_t>(s.samples.size()));
  for (const GuideSample& g : s.samples) PutGuideSample(w, g);
}

Status DecodeSnapshot(std::string_view payload, std::int64_t body_count, FrameSnapshot* out) {
  ByteReader r(payload);
  FrameSnapshot s;
  if (!r.I64(&s.frame) || !r.F64(&s.time)) return Ends("the frame index and time");
  auto get_bool = [&](bool* b, const char* what) -> Status {
    std::uint8_t u = 0;
    if (!r.U8(&u)) return Ends(what);
    if (u > 1) {
      return Status::Error(std::string("a ") + what + " flag is " + std::to_string(u) +
                           ", not 0 or 1");
    }
    *b = u == 1;
    return OkStatus();
  };

  std::uint32_t n = 0;
  if (Status st = GetCount(r, "pose", kPoseBytes, &n); !st.ok()) return st;
  if (n != body_count) {
    return Status::Error("the pose count is " + std::to_string(n) + ", the cache has " +
                         std::to_string(body_count) + " bodies");
  }
  s.poses.resize(n);
  for (BodyPose& p : s.poses) {
    double w = 0, x = 0, y = 0, z = 0;
    if (!GetVec3(r, &p.position) || !r.F64(&w) || !r.F64(&x) || !r.F64(&y) || !r.F64(&z)) {
      return Ends("a pose");
    }
    p.rotation = Quat(w, x, y, z);
    if (Status st = get_bool(&p.visible, "visible"); !st.ok()) return st;
  }

  if (Status st = GetCount(r, "guide", kGuideMinBytes, &n); !st.ok()) return st;
  s.guides.resize(n);
  for (GuideMark& g : s.guides) {
    std::int32_t body = 0;
    if (!r.I32(&body)) return Ends("a guide");
    g.body = body;
    if (Status st = get_bool(&g.active, "guide active"); !st.ok()) return st;
    if (!GetVec3(r, &g.target) || !GetVec3(r, &g.force)) return Ends("a guide");
    std::uint32_t nt = 0;
    if (Status st = GetCount(r, "trail point", kVec3Bytes, &nt); !st.ok()) return st;
    g.trail.resize(nt);
    for (Vec3& v : g.trail) {
      if (!GetVec3(r, &v)) return Ends("a trail");
    }
  }

  if (Status st = GetCount(r, "contact", kContactBytes, &n); !st.ok()) return st;
  s.contacts.resize(n);
  for (ContactMark& c : s.contacts) {
    std::int32_t a = 0, b = 0;
    if (!GetVec3(r, &c.point) || !GetVec3(r, &c.normal) || !r.I32(&a) || !r.I32(&b)) {
      return Ends("a contact");
    }
    c.body_a = a;
    c.body_b = b;
  }

  if (Status st = GetCount(r, "mesh", kMeshMinBytes, &n); !st.ok()) return st;
  s.meshes.resize(n);
  for (BodyMesh& m : s.meshes) {
    std::int32_t body = 0;
    if (!r.I32(&body)) return Ends("a mesh");
    m.body = body;
    std::uint32_t nv = 0;
    if (Status st = GetCount(r, "vertex", kVec3Bytes, &nv); !st.ok()) return st;
    m.mesh.vertices.resize(nv);
    for (Vec3& v : m.mesh.vertices) {
      if (!GetVec3(r, &v)) return Ends("a mesh");
    }
    std::uint32_t nt = 0;
    if (Status st = GetCount(r, "triangle", kTriangleBytes, &nt); !st.ok()) return st;
    m.mesh.triangles.resize(nt);
    for (auto& t : m.mesh.triangles) {
      for (int& k : t) {
        std::int32_t v = 0;
        if (!r.I32(&v)) return Ends("a mesh");
        k = v;
      }
    }
  }
  if (Status st = GetCount(r, "guidance sample", kGuideSampleBytes, &n); !st.ok()) return st;
  s.samples.resize(n);
  for (GuideSample& g : s.samples) {
    const std::size_t before = r.remaining();
    if (!GetGuideSample(r, &g)) {
      return before - r.remaining() == kGuideSampleBytes
                 ? Status::Error("a guidance sample has unknown flags")
                 : Ends("a guidance sample");
    }
  }
  if (r.remaining() != 0) {
    return Status::Error(std::to_string(r.remaining()) + " bytes are left after the snapshot");
  }
  if (Status st = ValidateSnapshot(s, body_count); !st.ok()) return st;
  *out = std::move(s);
  return OkStatus();
}

}  // namespace guidesim
