// glTF 2.0 export with tinygltf (the Debian package's shared library: no
// TINYGLTF_IMPLEMENTATION here). The mapping is documented in docs/export.md.
#include "gltf/gltf.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/atomic_file.h"
#include "deform/contact.h"
#include "deform/display.h"
#include "render/camera.h"
#include "render/tessellate.h"
#include "guidesim/version.h"

namespace guidesim {

double GltfSrgbToLinear(double c) {
  c = std::clamp(c, 0.0, 1.0);
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

double GltfRoughnessFromShininess(double shininess) {
  const double n = std::max(shininess, 0.0);
  return std::clamp(std::pow(2.0 / (n + 2.0), 0.25), 0.0, 1.0);
}

Quat GltfLookRotation(const Vec3& eye, const Vec3& target, const Vec3& up_hint) {
  // The renderer's LookAt (render/renderer.cpp), inverted: columns right, up, -forward.
  Vec3 forward = target - eye;
  forward = forward.norm() > 1e-12 ? forward.normalized() : Vec3(0, 0, -1);
  Vec3 right = forward.cross(up_hint);
  if (right.norm() < 1e-9) {
    right = forward.cross(std::abs(forward.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitZ());
  }
  right.normalize();
  const Vec3 up = right.cross(forward);
  Mat3 m;
  m.col(0) = right;
  m.col(1) = up;
  m.col(2) = -forward;
  return Quat(m).normalized();
}

double GltfLightIntensity(double scene_intensity) { return kPi * scene_intensity; }

namespace {

constexpr double kZNear = 0.05;   // the renderer's near plane (unit: m)
constexpr double kZFar = 500;     // the renderer's far plane (unit: m)

// One body's geometry in its body frame.
struct Geometry {
  std::vector<float> positions;  // xyz per vertex
  std::vector<float> normals;
  std::vector<std::uint32_t> indices;
  bool morph = false;            // a deformable body's rest mesh: per-frame surfaces apply
  TriMesh rest;                  // morph: the rest mesh (vertex order of the frames' meshes)
};

// One morph target: the vertices that moved (sorted), their position and normal deltas.
struct Target {
  std::vector<std::uint32_t> vertices;
  std::vector<float> dpos, dnrm;
  bool operator==(const Target&) const = default;
};

// The morph targets of one deformable body, each kept once: a body at rest shows the same
// surface frame after frame, and those frames share one target.
struct Targets {
  std::vector<Target> targets;
  std::vector<std::pair<std::int64_t, int>> shown;   // (frame, target), frames ascending
  std::unordered_multimap<std::uint64_t, int> by_hash;
};

std::uint64_t HashTarget(const Target& t) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a 64
  auto add = [&h](const void* data, size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < size; ++i) h = (h ^ p[i]) * 1099511628211ull;
  };
  add(t.vertices.data(), t.vertices.size() * sizeof(std::uint32_t));
  add(t.dpos.data(), t.dpos.size() * sizeof(float));
  add(t.dnrm.data(), t.dnrm.size() * sizeof(float));
  return h;
}

// Area-weighted vertex normals of a closed CCW mesh (unit; +Y where they vanish).
std::vector<Vec3> SmoothNormals(const TriMesh& mesh) {
  std::vector<Vec3> n(mesh.vertices.size(), Vec3::Zero());
  for (const auto& t : mesh.triangles) {
    const Vec3& a = mesh.vertices[static_cast<size_t>(t[0])];
    const Vec3& b = mesh.vertices[static_cast<size_t>(t[1])];
    const Vec3& c = mesh.vertices[static_cast<size_t>(t[2])];
    const Vec3 w = (b - a).cross(c - a);  // twice the area, along the normal
    for (int k = 0; k < 3; ++k) n[static_cast<size_t>(t[k])] += w;
  }
  for (Vec3& v : n) v = v.norm() > 1e-300 ? Vec3(v.normalized()) : Vec3(0, 1, 0);
  return n;
}

// Unit float normal (the validator checks unit length in float).
void PushNormal(const Vec3& n, std::vector<float>* out) {
  const Vec3 u = n.norm() > 1e-300 ? Vec3(n.normalized()) : Vec3(0, 1, 0);
  out->push_back(static_cast<float>(u.x()));
  out->push_back(static_cast<float>(u.y()));
  out->push_back(static_cast<float>(u.z()));
}

// Packs the buffer and makes bufferViews and accessors.
class BufferBuilder {
 public:
  explicit BufferBuilder(tinygltf::Model* model) : model_(model) {}
  std::vector<unsigned char>& data() { return data_; }

  int View(const void* bytes, size_t size, int target) {
    while (data_.size() % 4 != 0) data_.push_back(0);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = data_.size();
    view.byteLength = size;
    view.target = target;
    const auto* p = static_cast<const unsigned char*>(bytes);
    data_.insert(data_.end(), p, p + size);
    model_->bufferViews.push_back(std::move(view));
    return static_cast<int>(model_->bufferViews.size()) - 1;
  }

  // A float accessor of `components`-vectors (type VEC3 etc.), with min/max when asked.
  int Floats(const std::vector<float>& values, int components, int type, bool min_max,
             int target = 0) {
    const int view = View(values.data(), values.size() * sizeof(float), target);
    tinygltf::Accessor a;
    a.bufferView = view;
    a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    a.count = values.size() / static_cast<size_t>(components);
    a.type = type;
    if (min_max) MinMax(values, components, &a);
    model_->accessors.push_back(std::move(a));
    return static_cast<int>(model_->accessors.size()) - 1;
  }

  int Indices(const std::vector<std::uint32_t>& values) {
    const int view = View(values.data(), values.size() * sizeof(std::uint32_t),
                          TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    tinygltf::Accessor a;
    a.bufferView = view;
    a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    a.count = values.size();
    a.type = TINYGLTF_TYPE_SCALAR;
    model_->accessors.push_back(std::move(a));
    return static_cast<int>(model_->accessors.size()) - 1;
  }

  // A sparse float accessor of `count` elements, zero except at `where` (sorted), where it
  // holds `values`; min/max over all `count` elements when asked.
  // `where_view`: the bufferView of `where`, which several accessors may share.
  int Sparse(size_t count, int where_view, const std::vector<std::uint32_t>& where,
             const std::vector<float>& values, int components, int type, bool min_max) {
    tinygltf::Accessor a;
    a.bufferView = -1;
    a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    a.count = count;
    a.type = type;
    a.sparse.isSparse = true;
    a.sparse.count = static_cast<int>(where.size());
    a.sparse.indices.bufferView = where_view;
    a.sparse.indices.byteOffset = 0;
    a.sparse.indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    a.sparse.values.bufferView = View(values.data(), values.size() * sizeof(float), 0);
    a.sparse.values.byteOffset = 0;
    if (min_max) {
      MinMax(values, components, &a);
      if (where.size() < count) {  // the elements not listed are zero
        for (int k = 0; k < components; ++k) {
          a.minValues[static_cast<size_t>(k)] = std::min(a.minValues[static_cast<size_t>(k)], 0.0);
          a.maxValues[static_cast<size_t>(k)] = std::max(a.maxValues[static_cast<size_t>(k)], 0.0);
        }
      }
    }
    model_->accessors.push_back(std::move(a));
    return static_cast<int>(model_->accessors.size()) - 1;
  }

 private:
  static void MinMax(const std::vector<float>& values, int components, tinygltf::Accessor* a) {
    a->minValues.assign(static_cast<size_t>(components), std::numeric_limits<double>::infinity());
    a->maxValues.assign(static_cast<size_t>(components), -std::numeric_limits<double>::infinity());
    for (size_t i = 0; i < values.size(); ++i) {
      const size_t k = i % static_cast<size_t>(components);
      a->minValues[k] = std::min(a->minValues[k], static_cast<double>(values[i]));
      a->maxValues[k] = std::max(a->maxValues[k], static_cast<double>(values[i]));
    }
    if (values.empty()) {
      a->minValues.assign(static_cast<size_t>(components), 0.0);
      a->maxValues.assign(static_cast<size_t>(components), 0.0);
    }
  }

  tinygltf::Model* model_;
  std::vector<unsigned char> data_;
};

tinygltf::Value Number(double v) { return tinygltf::Value(v); }

}  // namespace

struct GltfExporter::Impl {
  const Model* model = nullptr;
  GltfOptions options;
  std::unique_ptr<CameraRig> rig;
  std::vector<Geometry> geometry;         // per body
  std::vector<int> material_of;           // per body: index into the glTF materials
  std::vector<Material> materials;        // the glTF materials' sources
  std::int64_t next_frame = 0;            // the frame AddFrame or SkipFrame expects
  std::int64_t first_frame = -1;          // the first added frame
  std::vector<float> times;               // per added frame
  std::vector<std::vector<float>> translations, rotations;  // per body, per added frame
  std::vector<std::vector<bool>> visible;
  std::vector<Quat> last_rotation;        // per body: the previous key (sign continuity)
  std::vector<float> camera_translations, camera_rotations;
  Quat camera_last = Quat::Identity();
  std::vector<Targets> targets;           // per body
  std::size_t estimated_bytes = 0;         // buffer bytes so far (for kMaxGltfBufferBytes)
  bool begun = false;

  bool CameraMoves() const {
    const Camera& c = model->camera;
    return c.follow_index >= 0 && c.follow_index < static_cast<int>(model->bodies.size());
  }
  Status CheckFrame(const FrameSnapshot& frame) const;
  Status AddTargets(const FrameSnapshot& frame);
  Status Build(std::string* bytes, GltfStats* stats);
};

GltfExporter::GltfExporter() : impl_(std::make_unique<Impl>()) {}
GltfExporter::~GltfExporter() = default;

Status GltfExporter::Begin(const Model& model, const GltfOptions& options) {
  Impl& d = *impl_;
  d = Impl{};
  d.model = &model;
  d.options = options;
  d.rig = std::make_unique<CameraRig>(model);
  // Planes: a square centred where the camera looks at t = 0 (as lib/render draws them).
  Vec3 plane_centre = model.camera.look_at;
  if (model.camera.follow_index >= 0 &&
      model.camera.follow_index < static_cast<int>(model.bodies.size())) {
    plane_centre = model.bodies[static_cast<size_t>(model.camera.follow_index)].position;
  }
  const render::TessellationParams params;
  const Material default_material;
  std::vector<int> gltf_material_of_scene(model.materials.size(), -1);
  int default_index = -1;
  for (const Body& body : model.bodies) {
    Geometry g;
    Status status;
    if (body.visual) {
      const Visual& visual = *body.visual;
      if (visual.mesh.triangles && !visual.mesh.triangles->triangles.empty()) {
        render::TriangleMesh mesh;
        render::AppendTriMesh(*visual.mesh.triangles, visual.rotation, visual.position, params,
                              &mesh);
        for (const render::Vertex& v : mesh.vertices) {
          g.positions.insert(g.positions.end(), v.position, v.position + 3);
          PushNormal(Vec3(v.normal[0], v.normal[1], v.normal[2]), &g.normals);
        }
        g.indices = std::move(mesh.indices);
      } else {
        status = Status::Error("visual mesh '" + visual.mesh.file +
                               "' has no triangles (its file was not loaded)");
      }
    } else if (body.deformable) {
      // The rest surface the frames deform, one glTF vertex per mesh vertex (the morph
      // targets move them), smooth normals.
      const deform::Flesh flesh = deform::FleshOf(body.shape, *body.deformable);
      g.rest = deform::MakeDisplayMesh(flesh, deform::kSceneDisplayDetail).rest;
      g.morph = true;
      const std::vector<Vec3> normals = SmoothNormals(g.rest);
      for (size_t i = 0; i < g.rest.vertices.size(); ++i) {
        for (int k = 0; k < 3; ++k) g.positions.push_back(static_cast<float>(g.rest.vertices[i][k]));
        PushNormal(normals[i], &g.normals);
      }
      for (const auto& t : g.rest.triangles) {
        for (int k = 0; k < 3; ++k) g.indices.push_back(static_cast<std::uint32_t>(t[static_cast<size_t>(k)]));
      }
    } else {
      const Vec3 centre_in_body = body.rotation.conjugate() * (plane_centre - body.position);
      render::TriangleMesh mesh;
      bool has_plane = false;
      status = render::AppendShape(body.shape, Quat::Identity(), Vec3::Zero(), centre_in_body,
                                   params, &mesh, &has_plane);
      for (const render::Vertex& v : mesh.vertices) {
        g.positions.insert(g.positions.end(), v.position, v.position + 3);
        PushNormal(Vec3(v.normal[0], v.normal[1], v.normal[2]), &g.normals);
      }
      g.indices = std::move(mesh.indices);
    }
    if (!status.ok()) return status.Prefixed("body '" + body.name + "': ");
    d.estimated_bytes += 4 * (g.positions.size() + g.normals.size() + g.indices.size());
    d.geometry.push_back(std::move(g));
    // Its material.
    int index = -1;
    if (body.material >= 0 && body.material < static_cast<int>(model.materials.size())) {
      int& m = gltf_material_of_scene[static_cast<size_t>(body.material)];
      if (m < 0) {
        m = static_cast<int>(d.materials.size());
        Material source = model.materials[static_cast<size_t>(body.material)];
        if (source.name.empty()) {  // the default material, or an inline one
          const bool is_default =
              source.color.r == default_material.color.r &&
              source.color.g == default_material.color.g &&
              source.color.b == default_material.color.b &&
              source.specular == default_material.specular &&
              source.shininess == default_material.shininess && !source.checker;
          source.name = is_default ? "default" : body.name + "_material";
        }
        d.materials.push_back(source);
      }
      index = m;
    } else {
      if (default_index < 0) {
        default_index = static_cast<int>(d.materials.size());
        Material source = default_material;
        source.name = "default";
        d.materials.push_back(source);
      }
      index = default_index;
    }
    d.material_of.push_back(index);
  }
  const size_t n = model.bodies.size();
  d.translations.resize(n);
  d.rotations.resize(n);
  d.visible.resize(n);
  d.last_rotation.assign(n, Quat::Identity());
  d.targets.resize(n);
  d.begun = true;
  return OkStatus();
}

Status GltfExporter::Impl::CheckFrame(const FrameSnapshot& frame) const {
  if (!begun) return Status::Error("the glTF export was not begun");
  if (frame.frame != next_frame) {
    return Status::Error("the glTF export got frame " + std::to_string(frame.frame) +
                         " where frame " + std::to_string(next_frame) +
                         " was due: frames must come in order from frame 0");
  }
  if (frame.poses.size() != model->bodies.size()) {
    return Status::Error("frame " + std::to_string(frame.frame) + ": " +
                         std::to_string(frame.poses.size()) + " poses for " +
                         std::to_string(model->bodies.size()) + " bodies");
  }
  return OkStatus();
}

Status GltfExporter::SkipFrame(const FrameSnapshot& frame) {
  Impl& d = *impl_;
  if (Status s = d.CheckFrame(frame); !s.ok()) return s;
  if (d.first_frame >= 0) {
    return Status::Error("the glTF export got frame " + std::to_string(frame.frame) +
                         " to skip after frames were added");
  }
  d.rig->Advance(frame.poses);
  ++d.next_frame;
  return OkStatus();
}

Status GltfExporter::Impl::AddTargets(const FrameSnapshot& frame) {
  const std::string at = "frame " + std::to_string(frame.frame) + ": ";
  const int bodies = static_cast<int>(model->bodies.size());
  int previous = -1;
  for (const BodyMesh& m : frame.meshes) {
    if (m.body < 0 || m.body >= bodies) {
      return Status::Error(at + "a per-frame mesh names body " + std::to_string(m.body) +
                           ", but the scene has " + std::to_string(bodies) + " bodies");
    }
    const size_t b = static_cast<size_t>(m.body);
    const std::string name = "body '" + model->bodies[b].name + "'";
    if (m.body == previous) return Status::Error(at + name + " has two per-frame meshes");
    if (m.body < previous) {
      return Status::Error(at + "the per-frame meshes are not in body order (" + name +
                           " after body '" + model->bodies[static_cast<size_t>(previous)].name +
                           "')");
    }
    previous = m.body;
    const Geometry& g = geometry[b];
    if (!g.morph) {
      return Status::Error(at + name +
                           " has a per-frame mesh, but the export keeps per-frame surfaces "
                           "only for deformable bodies drawn with their rest mesh");
    }
    if (m.mesh.vertices.size() != g.rest.vertices.size()) {
      return Status::Error(at + name + ": per-frame mesh has " +
                           std::to_string(m.mesh.vertices.size()) + " vertices, the rest mesh " +
                           std::to_string(g.rest.vertices.size()) +
                           " (a morph target moves the rest mesh's vertices)");
    }
    if (m.mesh.triangles != g.rest.triangles) {
      return Status::Error(at + name + ": per-frame mesh has other triangles than the rest "
                           "mesh (" + std::to_string(m.mesh.triangles.size()) + " against " +
                           std::to_string(g.rest.triangles.size()) +
                           "): a morph target keeps the rest mesh's triangles");
    }
    if (Status s = render::CheckTriMesh(m.mesh); !s.ok()) {
      return s.Prefixed(at + name + ": per-frame mesh: ");
    }
    // The deltas of the vertices whose position or normal changed (in float).
    const std::vector<Vec3> normals = SmoothNormals(m.mesh);
    Target t;
    for (size_t v = 0; v < m.mesh.vertices.size(); ++v) {
      float dp[3], dn[3];
      bool moved = false;
      for (int k = 0; k < 3; ++k) {
        dp[k] = static_cast<float>(m.mesh.vertices[v][k]) - g.positions[3 * v + static_cast<size_t>(k)];
        dn[k] = static_cast<float>(normals[v][k]) - g.normals[3 * v + static_cast<size_t>(k)];
        moved = moved || dp[k] != 0.0f || dn[k] != 0.0f;
      }
      if (!moved) continue;
      t.vertices.push_back(static_cast<std::uint32_t>(v));
      t.dpos.insert(t.dpos.end(), dp, dp + 3);
      t.dnrm.insert(t.dnrm.end(), dn, dn + 3);
    }
    if (t.vertices.empty()) continue;  // the rest surface: no target needed
    Targets& body_targets = targets[b];
    const std::uint64_t hash = HashTarget(t);
    int same = -1;
    for (auto [it, end] = body_targets.by_hash.equal_range(hash); it != end; ++it) {
      if (body_targets.targets[static_cast<size_t>(it->second)] == t) same = it->second;
    }
    estimated_bytes += 8;  // its weight: a sparse index and a value
    if (same >= 0) {
      body_targets.shown.emplace_back(frame.frame, same);
      continue;
    }
    if (static_cast<int>(body_targets.targets.size()) >= kMaxGltfMorphTargets) {
      return Status::Error(at + name + ": more than " + std::to_string(kMaxGltfMorphTargets) +
                           " frames with a deformed surface: the export's limit of morph "
                           "targets per body (kMaxGltfMorphTargets) is reached");
    }
    estimated_bytes += 4 * (t.vertices.size() * 7) + 8;
    const int index = static_cast<int>(body_targets.targets.size());
    body_targets.by_hash.emplace(hash, index);
    body_targets.shown.emplace_back(frame.frame, index);
    body_targets.targets.push_back(std::move(t));
  }
  return OkStatus();
}

Status GltfExporter::AddFrame(const FrameSnapshot& frame) {
  Impl& d = *impl_;
  if (Status s = d.CheckFrame(frame); !s.ok()) return s;
  if (Status s = d.AddTargets(frame); !s.ok()) return s;
  if (d.first_frame < 0) d.first_frame = frame.frame;
  d.rig->Advance(frame.poses);
  ++d.next_frame;
  d.times.push_back(static_cast<float>(static_cast<double>(frame.frame) / d.model->fps));
  for (size_t b = 0; b < frame.poses.size(); ++b) {
    const BodyPose& pose = frame.poses[b];
    for (int k = 0; k < 3; ++k) d.translations[b].push_back(static_cast<float>(pose.position[k]));
    Quat q = pose.rotation.normalized();
    if (q.dot(d.last_rotation[b]) < 0) q.coeffs() = -q.coeffs();  // the short way round
    d.last_rotation[b] = q;
    for (double c : {q.x(), q.y(), q.z(), q.w()}) d.rotations[b].push_back(static_cast<float>(c));
    d.visible[b].push_back(pose.visible);
  }
  const CameraView view = d.rig->View();
  Quat q = GltfLookRotation(view.eye, view.target, view.up);
  if (q.dot(d.camera_last) < 0) q.coeffs() = -q.coeffs();
  d.camera_last = q;
  for (int k = 0; k < 3; ++k) d.camera_translations.push_back(static_cast<float>(view.eye[k]));
  for (double c : {q.x(), q.y(), q.z(), q.w()}) d.camera_rotations.push_back(static_cast<float>(c));
  // Keys: time, translation, rotation, scale per body, the camera's, the morph weights.
  d.estimated_bytes += 4 + frame.poses.size() * 44 + 28;
  if (d.estimated_bytes > kMaxGltfBufferBytes) {
    return Status::Error("frame " + std::to_string(frame.frame) + ": the glTF buffer would hold "
                         "more than " + std::to_string(kMaxGltfBufferBytes) +
                         " bytes (kMaxGltfBufferBytes): export fewer frames (--frames)");
  }
  return OkStatus();
}

Status GltfExporter::Impl::Build(std::string* bytes, GltfStats* stats) {
  if (!begun) return Status::Error("the glTF export was not begun");
  if (times.empty()) return Status::Error("the glTF export has no frame");
  const Model& m = *model;
  tinygltf::Model g;
  BufferBuilder buffer(&g);
  buffer.data().reserve(estimated_bytes + estimated_bytes / 8 + 4096);
  g.asset.version = "2.0";
  g.asset.generator = options.generator;

  tinygltf::Value::Object extras;
  extras["fps"] = Number(m.fps);
  extras["frame_count"] = tinygltf::Value(static_cast<int>(times.size()));
  extras["first_frame"] = tinygltf::Value(static_cast<int>(first_frame));
  extras["timestep"] = Number(m.timestep);
  extras["version"] = tinygltf::Value(std::string(kVersion));
  extras["scene"] = tinygltf::Value(m.name);
  Vec3 ambient(0, 0, 0);
  for (const Light& light : m.lights) {
    if (light.type != LightType::kAmbient) continue;
    ambient += Vec3(GltfSrgbToLinear(light.color.r), GltfSrgbToLinear(light.color.g),
                    GltfSrgbToLinear(light.color.b)) * light.intensity;
  }
  extras["ambient_linear"] = tinygltf::Value(tinygltf::Value::Array{
      Number(ambient.x()), Number(ambient.y()), Number(ambient.z())});
  tinygltf::Value::Object root;
  root["guidesim"] = tinygltf::Value(extras);
  g.asset.extras = tinygltf::Value(root);

  // Materials.
  for (const Material& source : materials) {
    tinygltf::Material mat;
    mat.name = source.name;
    mat.pbrMetallicRoughness.baseColorFactor = {GltfSrgbToLinear(source.color.r),
                                                GltfSrgbToLinear(source.color.g),
                                                GltfSrgbToLinear(source.color.b), 1.0};
    mat.pbrMetallicRoughness.metallicFactor = 0.0;
    mat.pbrMetallicRoughness.roughnessFactor = GltfRoughnessFromShininess(source.shininess);
    mat.doubleSided = false;
    if (source.checker) {
      tinygltf::Value::Object checker;
      checker["checker_color_linear"] = tinygltf::Value(tinygltf::Value::Array{
          Number(GltfSrgbToLinear(source.checker_color.r)),
          Number(GltfSrgbToLinear(source.checker_color.g)),
          Number(GltfSrgbToLinear(source.checker_color.b))});
      checker["checker_size"] = Number(source.checker_size);
      tinygltf::Value::Object e;
      e["guidesim"] = tinygltf::Value(checker);
      mat.extras = tinygltf::Value(e);
    }
    g.materials.push_back(std::move(mat));
  }

  tinygltf::Scene scene;
  scene.name = m.name;
  scene.extras = g.asset.extras;
  // The time keys, shared by every sampler.
  const int input = buffer.Floats(times, 1, TINYGLTF_TYPE_SCALAR, true);
  tinygltf::Animation animation;
  animation.name = m.name;
  auto channel = [&](int node, const char* path, int output, const char* interpolation) {
    tinygltf::AnimationSampler sampler;
    sampler.input = input;
    sampler.output = output;
    sampler.interpolation = interpolation;
    animation.samplers.push_back(std::move(sampler));
    tinygltf::AnimationChannel c;
    c.sampler = static_cast<int>(animation.samplers.size()) - 1;
    c.target_node = node;
    c.target_path = path;
    animation.channels.push_back(std::move(c));
  };
  const size_t frames = times.size();
  int morph_targets = 0;

  // Bodies.
  for (size_t b = 0; b < m.bodies.size(); ++b) {
    const Geometry& geo = geometry[b];
    tinygltf::Node node;
    node.name = m.bodies[b].name;
    if (!geo.indices.empty()) {
      tinygltf::Primitive primitive;
      primitive.mode = TINYGLTF_MODE_TRIANGLES;
      primitive.material = material_of[b];
      primitive.attributes["POSITION"] =
          buffer.Floats(geo.positions, 3, TINYGLTF_TYPE_VEC3, true, TINYGLTF_TARGET_ARRAY_BUFFER);
      primitive.attributes["NORMAL"] =
          buffer.Floats(geo.normals, 3, TINYGLTF_TYPE_VEC3, false, TINYGLTF_TARGET_ARRAY_BUFFER);
      primitive.indices = buffer.Indices(geo.indices);
      const size_t vertex_count = geo.positions.size() / 3;
      for (const Target& t : targets[b].targets) {
        std::map<std::string, int> target;
        const int where = buffer.View(t.vertices.data(), t.vertices.size() * sizeof(std::uint32_t), 0);
        target["POSITION"] =
            buffer.Sparse(vertex_count, where, t.vertices, t.dpos, 3, TINYGLTF_TYPE_VEC3, true);
        target["NORMAL"] =
            buffer.Sparse(vertex_count, where, t.vertices, t.dnrm, 3, TINYGLTF_TYPE_VEC3, false);
        primitive.targets.push_back(std::move(target));
      }
      tinygltf::Mesh mesh;
      mesh.name = m.bodies[b].name;
      mesh.primitives.push_back(std::move(primitive));
      if (!targets[b].targets.empty()) mesh.weights.assign(targets[b].targets.size(), 0.0);
      g.meshes.push_back(std::move(mesh));
      node.mesh = static_cast<int>(g.meshes.size()) - 1;
    }
    // The static transform: the first exported frame's pose.
    node.translation = {translations[b][0], translations[b][1], translations[b][2]};
    node.rotation = {rotations[b][0], rotations[b][1], rotations[b][2], rotations[b][3]};
    const int index = static_cast<int>(g.nodes.size());
    const bool ever_hidden =
        std::find(visible[b].begin(), visible[b].end(), false) != visible[b].end();
    if (!visible[b][0]) node.scale = {0, 0, 0};
    g.nodes.push_back(std::move(node));
    scene.nodes.push_back(index);
    channel(index, "translation", buffer.Floats(translations[b], 3, TINYGLTF_TYPE_VEC3, false),
            "LINEAR");
    channel(index, "rotation", buffer.Floats(rotations[b], 4, TINYGLTF_TYPE_VEC4, false),
            "LINEAR");
    if (ever_hidden) {
      std::vector<float> scale;
      for (bool v : visible[b]) scale.insert(scale.end(), 3, v ? 1.0f : 0.0f);
      channel(index, "scale", buffer.Floats(scale, 3, TINYGLTF_TYPE_VEC3, false), "STEP");
    }
    if (!targets[b].targets.empty()) {
      // frames x targets weights, zero but for the frame's own target: sparse.
      const size_t n = targets[b].targets.size();
      const size_t count = frames * n;
      if (count > std::numeric_limits<std::uint32_t>::max()) {
        return Status::Error("body '" + m.bodies[b].name + "': " + std::to_string(frames) +
                             " frames x " + std::to_string(n) +
                             " morph targets: too many morph weights for one animation "
                             "channel (the limit is 4294967295): export fewer frames");
      }
      std::vector<std::uint32_t> where;
      std::vector<float> ones;
      for (const auto& [frame, target] : targets[b].shown) {
        const size_t f = static_cast<size_t>(frame - first_frame);
        where.push_back(static_cast<std::uint32_t>(f * n + static_cast<size_t>(target)));
        ones.push_back(1.0f);
      }
      const int view = buffer.View(where.data(), where.size() * sizeof(std::uint32_t), 0);
      channel(index, "weights",
              buffer.Sparse(count, view, where, ones, 1, TINYGLTF_TYPE_SCALAR, false), "STEP");
      morph_targets += static_cast<int>(n);
    }
  }

  // The camera.
  {
    tinygltf::Camera camera;
    camera.name = "camera";
    camera.type = "perspective";
    camera.perspective.yfov = m.camera.fov;
    camera.perspective.aspectRatio =
        static_cast<double>(m.render.width) / static_cast<double>(m.render.height);
    camera.perspective.znear = kZNear;
    camera.perspective.zfar = kZFar;
    g.cameras.push_back(std::move(camera));
    tinygltf::Node node;
    node.name = "guidesim.camera";
    node.camera = 0;
    node.translation = {camera_translations[0], camera_translations[1], camera_translations[2]};
    node.rotation = {camera_rotations[0], camera_rotations[1], camera_rotations[2],
                     camera_rotations[3]};
    const int index = static_cast<int>(g.nodes.size());
    g.nodes.push_back(std::move(node));
    scene.nodes.push_back(index);
    if (CameraMoves()) {
      channel(index, "translation",
              buffer.Floats(camera_translations, 3, TINYGLTF_TYPE_VEC3, false), "LINEAR");
      channel(index, "rotation", buffer.Floats(camera_rotations, 4, TINYGLTF_TYPE_VEC4, false),
              "LINEAR");
    }
  }

  // The lights (the ambient ones have no glTF equivalent: asset.extras.guidesim).
  for (size_t i = 0; i < m.lights.size(); ++i) {
    const Light& light = m.lights[i];
    if (light.type == LightType::kAmbient) continue;
    tinygltf::Light l;
    l.name = "light_" + std::to_string(i);
    l.color = {GltfSrgbToLinear(light.color.r), GltfSrgbToLinear(light.color.g),
               GltfSrgbToLinear(light.color.b)};
    l.intensity = GltfLightIntensity(light.intensity);
    tinygltf::Node node;
    node.name = "guidesim.light_" + std::to_string(i);
    if (light.type == LightType::kPoint) {
      l.type = "point";
      node.translation = {light.position.x(), light.position.y(), light.position.z()};
    } else {
      l.type = "directional";
      const Vec3 dir = light.direction.norm() > 1e-12 ? Vec3(light.direction.normalized())
                                                      : Vec3(0, -1, 0);
      const Quat q = GltfLookRotation(Vec3::Zero(), dir, Vec3::UnitY());
      node.rotation = {q.x(), q.y(), q.z(), q.w()};
      tinygltf::Value::Object e, ge;
      ge["shadows"] = tinygltf::Value(light.shadows);
      e["guidesim"] = tinygltf::Value(ge);
      l.extras = tinygltf::Value(e);
    }
    g.lights.push_back(std::move(l));
    tinygltf::Value::Object ext;
    ext["light"] = tinygltf::Value(static_cast<int>(g.lights.size()) - 1);
    node.extensions["KHR_lights_punctual"] = tinygltf::Value(ext);
    const int index = static_cast<int>(g.nodes.size());
    g.nodes.push_back(std::move(node));
    scene.nodes.push_back(index);
  }

  g.animations.push_back(std::move(animation));
  g.scenes.push_back(std::move(scene));
  g.defaultScene = 0;
  if (buffer.data().size() > kMaxGltfBufferBytes) {
    return Status::Error("the glTF buffer would hold " + std::to_string(buffer.data().size()) +
                         " bytes, more than the limit of " + std::to_string(kMaxGltfBufferBytes) +
                         " (kMaxGltfBufferBytes): export fewer frames (--frames)");
  }
  while (buffer.data().size() % 4 != 0) buffer.data().push_back(0);
  tinygltf::Buffer data;
  data.data = std::move(buffer.data());
  const size_t buffer_bytes = data.data.size();
  g.buffers.push_back(std::move(data));

  std::ostringstream out;
  tinygltf::TinyGLTF writer;
  bool ok = false;
  try {
    ok = writer.WriteGltfSceneToStream(&g, out, /*prettyPrint=*/!options.binary,
                                       /*writeBinary=*/options.binary);
  } catch (const std::exception& e) {
    return Status::Error(std::string("writing the glTF failed: ") + e.what());
  }
  if (!ok) return Status::Error("writing the glTF failed (tinygltf)");
  *bytes = std::move(out).str();
  if (stats) {
    stats->frames = static_cast<std::int64_t>(frames);
    stats->bodies = static_cast<int>(m.bodies.size());
    stats->morph_targets = morph_targets;
    stats->buffer_bytes = buffer_bytes;
    stats->file_bytes = bytes->size();
  }
  return OkStatus();
}

Status GltfExporter::Finish(std::string* bytes, GltfStats* stats) {
  return impl_->Build(bytes, stats);
}

Status GltfExporter::Write(const std::string& path, GltfStats* stats) {
  std::string bytes;
  if (Status s = Finish(&bytes, stats); !s.ok()) return s;
  return WriteFileAtomically(path, bytes);
}

}  // namespace guidesim
