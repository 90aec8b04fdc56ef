#include "render/tessellate.h"

#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

namespace guidesim::render {
namespace {

// Writes shape-frame points and normals through bodyFromShape.
class MeshWriter {
 public:
  MeshWriter(const Quat& rotation, const Vec3& translation, TriangleMesh* mesh)
      : rotation_(rotation.toRotationMatrix()), translation_(translation), mesh_(mesh) {}

  std::uint32_t Add(const Vec3& position, const Vec3& normal) {
    const Vec3 p = rotation_ * position + translation_;
    const Vec3 n = (rotation_ * normal).normalized();
    Vertex v{};
    for (int k = 0; k < 3; ++k) {
      v.position[k] = static_cast<float>(p[k]);
      v.normal[k] = static_cast<float>(n[k]);
    }
    mesh_->vertices.push_back(v);
    return static_cast<std::uint32_t>(mesh_->vertices.size() - 1);
  }
  void Triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    mesh_->indices.insert(mesh_->indices.end(), {a, b, c});
  }

 private:
  Mat3 rotation_;
  Vec3 translation_;
  TriangleMesh* mesh_;
};

// A capsule along Y (cap centres at +-half_length) from latitude/longitude rows; a sphere
// when half_length is 0. The equator row is doubled for a capsule: the band between the two
// copies is the cylinder.
void AddCapsule(double radius, double half_length, const TessellationParams& params,
                MeshWriter* out) {
  const int slices = params.sphere_slices;
  const int stacks = params.sphere_stacks + params.sphere_stacks % 2;
  struct Row {
    double theta, y_offset;
  };
  std::vector<Row> rows;
  for (int i = 0; i <= stacks / 2; ++i) rows.push_back({kPi * i / stacks, half_length});
  for (int i = stacks / 2 + (half_length > 0 ? 0 : 1); i <= stacks; ++i) {
    rows.push_back({kPi * i / stacks, -half_length});
  }
  std::vector<std::uint32_t> ids;
  for (const Row& row : rows) {
    for (int j = 0; j <= slices; ++j) {
      const double phi = 2 * kPi * j / slices;
      const Vec3 dir(std::sin(row.theta) * std::sin(phi), std::cos(row.theta),
                     std::sin(row.theta) * std::cos(phi));
      ids.push_back(out->Add(radius * dir + Vec3(0, row.y_offset, 0), dir));
    }
  }
  const int stride = slices + 1;
  for (size_t r = 0; r + 1 < rows.size(); ++r) {
    for (int j = 0; j < slices; ++j) {
      const std::uint32_t a = ids[r * stride + j], b = ids[(r + 1) * stride + j];
      const std::uint32_t c = ids[(r + 1) * stride + j + 1], d = ids[r * stride + j + 1];
      // a and d coincide at the north pole, b and c at the south pole.
      if (r + 2 != rows.size()) out->Triangle(a, b, c);
      if (r != 0) out->Triangle(a, c, d);
    }
  }
}

void AddCylinder(double radius, double half_length, const TessellationParams& params,
                 MeshWriter* out) {
  const int slices = params.cylinder_slices;
  std::vector<std::uint32_t> top, bottom, top_cap, bottom_cap;
  for (int j = 0; j <= slices; ++j) {
    const double phi = 2 * kPi * j / slices;
    const Vec3 radial(std::sin(phi), 0, std::cos(phi));
    top.push_back(out->Add(radius * radial + Vec3(0, half_length, 0), radial));
    bottom.push_back(out->Add(radius * radial - Vec3(0, half_length, 0), radial));
    top_cap.push_back(out->Add(radius * radial + Vec3(0, half_length, 0), Vec3::UnitY()));
    bottom_cap.push_back(out->Add(radius * radial - Vec3(0, half_length, 0), -Vec3::UnitY()));
  }
  const std::uint32_t top_centre = out->Add(Vec3(0, half_length, 0), Vec3::UnitY());
  const std::uint32_t bottom_centre = out->Add(Vec3(0, -half_length, 0), -Vec3::UnitY());
  for (int j = 0; j < slices; ++j) {
    out->Triangle(top[j], bottom[j], bottom[j + 1]);
    out->Triangle(top[j], bottom[j + 1], top[j + 1]);
    out->Triangle(top_centre, top_cap[j], top_cap[j + 1]);
    out->Triangle(bottom_centre, bottom_cap[j + 1], bottom_cap[j]);
  }
}

void AddBox(const Vec3& size, MeshWriter* out) {
  const Vec3 h = 0.5 * size;
  // (normal, u, v) with u x v = normal: corners (-u,-v), (u,-v), (u,v), (-u,v) run
  // counter-clockwise seen from outside.
  const Vec3 x = Vec3::UnitX(), y = Vec3::UnitY(), z = Vec3::UnitZ();
  const Vec3 faces[6][3] = {{x, y, z}, {-x, z, y}, {y, z, x}, {-y, x, z}, {z, x, y}, {-z, y, x}};
  for (const auto& f : faces) {
    const Vec3 n = f[0].cwiseProduct(h), u = f[1].cwiseProduct(h), v = f[2].cwiseProduct(h);
    const std::uint32_t a = out->Add(n - u - v, f[0]), b = out->Add(n + u - v, f[0]);
    const std::uint32_t c = out->Add(n + u + v, f[0]), d = out->Add(n - u + v, f[0]);
    out->Triangle(a, b, c);
    out->Triangle(a, c, d);
  }
}

// A square on the plane n.x = offset, centred at the point of the plane nearest `centre`,
// facing +n (the solid side n.x <= offset lies behind it).
void AddPlane(const Vec3& normal, double offset, const Vec3& centre, double half_size,
              MeshWriter* out) {
  const Vec3 n = normal.normalized();
  const Vec3 c = centre - (n.dot(centre) - offset) * n;
  const Vec3 helper = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 u = helper.cross(n).normalized() * half_size;   // u x v = n
  const Vec3 v = n.cross(u);
  const std::uint32_t a = out->Add(c - u - v, n), b = out->Add(c + u - v, n);
  const std::uint32_t d = out->Add(c + u + v, n), e = out->Add(c - u + v, n);
  out->Triangle(a, b, d);
  out->Triangle(a, d, e);
}

}  // namespace

void AppendTriMesh(const TriMesh& triangles, const Quat& body_from_shape_rotation,
                   const Vec3& body_from_shape_translation, const TessellationParams& params,
                   TriangleMesh* mesh) {
  MeshWriter out(body_from_shape_rotation, body_from_shape_translation, mesh);
  const std::vector<Vec3>& vertices = triangles.vertices;
  const size_t count = triangles.triangles.size();
  // Area-weighted face normals (|cross| = twice the area) and their directions.
  std::vector<Vec3> area_normal(count), direction(count);
  for (size_t f = 0; f < count; ++f) {
    const auto& t = triangles.triangles[f];
    area_normal[f] = (vertices[t[1]] - vertices[t[0]]).cross(vertices[t[2]] - vertices[t[0]]);
    const double n = area_normal[f].norm();
    direction[f] = n > 0 ? Vec3(area_normal[f] / n) : Vec3::Zero();
  }
  // The triangles around each vertex, in increasing order (so that equal subsets give
  // bit-identical sums below).
  std::vector<std::vector<std::uint32_t>> around(vertices.size());
  for (size_t f = 0; f < count; ++f) {
    for (int k : triangles.triangles[f]) around[k].push_back(static_cast<std::uint32_t>(f));
  }
  const double cos_crease = std::cos(DegToRad(params.crease_angle_deg));
  // Output vertices already made for a vertex: (normal, id).
  std::vector<std::vector<std::pair<Vec3, std::uint32_t>>> made(vertices.size());
  for (size_t f = 0; f < count; ++f) {
    std::uint32_t ids[3];
    for (int c = 0; c < 3; ++c) {
      const int v = triangles.triangles[f][c];
      Vec3 sum = Vec3::Zero();
      for (std::uint32_t g : around[v]) {
        if (g == f || direction[g].dot(direction[f]) >= cos_crease) sum += area_normal[g];
      }
      Vec3 normal = sum.norm() > 0 ? Vec3(sum.normalized()) : direction[f];
      if (normal.isZero()) normal = Vec3::UnitY();  // a degenerate triangle in a degenerate fan
      std::uint32_t id = 0;
      bool found = false;
      for (const auto& [n, existing] : made[v]) {
        if (n == normal) {
          id = existing;
          found = true;
          break;
        }
      }
      if (!found) {
        id = out.Add(vertices[v], normal);
        made[v].emplace_back(normal, id);
      }
      ids[c] = id;
    }
    out.Triangle(ids[0], ids[1], ids[2]);
  }
}

namespace {

std::string Number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", v);
  return buffer;
}

}  // namespace

Status CheckTriMesh(const TriMesh& triangles) {
  const std::vector<Vec3>& vertices = triangles.vertices;
  for (size_t v = 0; v < vertices.size(); ++v) {
    const Vec3& p = vertices[v];
    const bool finite = p.allFinite();
    if (!finite || p.cwiseAbs().maxCoeff() > kMaxFrameMeshCoordinate) {
      const std::string what =
          finite ? "has a coordinate past the limit of " +
                       std::to_string(static_cast<long long>(kMaxFrameMeshCoordinate)) + " m"
                 : std::string("is not finite");
      return Status::Error("vertex " + std::to_string(v) + " " + what + " (" + Number(p.x()) +
                           ", " + Number(p.y()) + ", " + Number(p.z()) + ")");
    }
  }
  for (size_t f = 0; f < triangles.triangles.size(); ++f) {
    for (const int k : triangles.triangles[f]) {
      if (k < 0 || static_cast<size_t>(k) >= vertices.size()) {
        return Status::Error("triangle " + std::to_string(f) + " refers to vertex " +
                             std::to_string(k) + ", but the mesh has " +
                             std::to_string(vertices.size()) + " vertices");
      }
    }
  }
  return OkStatus();
}

Status AppendShape(const Shape& shape, const Quat& body_from_shape_rotation,
                   const Vec3& body_from_shape_translation, const Vec3& plane_centre,
                   const TessellationParams& params, TriangleMesh* mesh, bool* has_plane) {
  MeshWriter out(body_from_shape_rotation, body_from_shape_translation, mesh);
  switch (shape.kind) {
    case ShapeKind::kSphere:
      AddCapsule(shape.radius, 0, params, &out);
      return OkStatus();
    case ShapeKind::kCapsule:
      AddCapsule(shape.radius, 0.5 * shape.length, params, &out);
      return OkStatus();
    case ShapeKind::kCylinder:
      AddCylinder(shape.radius, 0.5 * shape.length, params, &out);
      return OkStatus();
    case ShapeKind::kBox:
      AddBox(shape.size, &out);
      return OkStatus();
    case ShapeKind::kPlane: {
      // plane_centre is in the body frame; the plane itself is given in the shape frame.
      const Vec3 centre_in_shape =
          body_from_shape_rotation.conjugate() * (plane_centre - body_from_shape_translation);
      AddPlane(shape.normal, shape.offset, centre_in_shape, params.plane_half_size, &out);
      *has_plane = true;
      return OkStatus();
    }
    case ShapeKind::kMesh:
      if (!shape.mesh.triangles || shape.mesh.triangles->triangles.empty()) {
        return Status::Error("mesh '" + shape.mesh.file +
                             "' has no triangles (its file was not loaded)");
      }
      AppendTriMesh(*shape.mesh.triangles, body_from_shape_rotation, body_from_shape_translation,
                    params, mesh);
      return OkStatus();
    case ShapeKind::kCompound:
      for (const ShapeChild& child : shape.children) {
        const Quat rotation = body_from_shape_rotation * child.rotation;
        const Vec3 translation =
            body_from_shape_rotation * child.position + body_from_shape_translation;
        const Status status = AppendShape(child.shape, rotation, translation, plane_centre,
                                          params, mesh, has_plane);
        if (!status.ok()) return status;
      }
      return OkStatus();
  }
  return Status::Error("unknown shape kind");
}

}  // namespace guidesim::render
