#include "render/overlay.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace guidesim::render {
namespace {

using Rgb = std::array<float, 3>;

constexpr Rgb Srgb(int r, int g, int b) {
  return {static_cast<float>(r) / 255.0f, static_cast<float>(g) / 255.0f,
          static_cast<float>(b) / 255.0f};
}
// Keep in step with the table in overlay.h (the tests check these values).
constexpr Rgb kPathColor = Srgb(0xff, 0xbe, 0x00);
constexpr Rgb kTrailColor = Srgb(0x00, 0xe6, 0xff);
constexpr Rgb kContactColor = Srgb(0x28, 0xe6, 0x46);
constexpr Rgb kForceColor = Srgb(0xf0, 0x1e, 0x1e);
constexpr Rgb kTargetColor = Srgb(0xff, 0x00, 0xdc);
constexpr Rgb kOutlineColor = Srgb(0x1a, 0x1a, 0x1a);

constexpr int kDiscSegments = 20;
constexpr double kTargetRadius = 0.08;     // (unit: m)
constexpr double kHeadHalfWidth = 0.38;    // arrowhead half width / length
constexpr double kShaftIntoHead = 0.75;    // the shaft ends this far into the head

// Pixel sizes given at 720p, scaled with the image height, with a floor in pixels.
struct Style {
  double scale = 1;
  double Px(double at_720p, double floor) const { return std::max(at_720p * scale, floor); }
  // Outlines thinner than this many pixels are left out (they would only smudge the edge).
  double Outline(double at_720p) const {
    const double o = at_720p * scale;
    return o >= 0.4 ? o : 0.0;
  }
};

void Put(float* dst, const Vec3& v) {
  dst[0] = static_cast<float>(v.x());
  dst[1] = static_cast<float>(v.y());
  dst[2] = static_cast<float>(v.z());
}
void Put(float* dst, const Rgb& c) { std::copy(c.begin(), c.end(), dst); }

// Finite points, consecutive duplicates merged.
std::vector<Vec3> Clean(const std::vector<Vec3>& points) {
  std::vector<Vec3> out;
  out.reserve(points.size());
  for (const Vec3& p : points) {
    if (!p.allFinite()) continue;
    if (!out.empty() && (p - out.back()).squaredNorm() < 1e-18) continue;
    out.push_back(p);
  }
  return out;
}

void AddPolyline(const std::vector<Vec3>& points, double half_width, const Rgb& color,
                 std::vector<OverlayLineVertex>* out) {
  const size_t n = points.size();
  for (size_t i = 0; i + 1 < n; ++i) {
    const Vec3& a = points[i];
    const Vec3& b = points[i + 1];
    const Vec3& prev = i > 0 ? points[i - 1] : a;
    const Vec3& next = i + 2 < n ? points[i + 2] : b;
    OverlayLineVertex corners[4];
    for (int k = 0; k < 4; ++k) {
      OverlayLineVertex& v = corners[k];
      Put(v.prev, prev);
      Put(v.a, a);
      Put(v.b, b);
      Put(v.next, next);
      v.shape[0] = k < 2 ? 0.0f : 1.0f;
      v.shape[1] = (k % 2 == 0) ? -1.0f : 1.0f;
      v.shape[2] = static_cast<float>(half_width);
      Put(v.color, color);
    }
    for (int k : {0, 1, 2, 2, 1, 3}) out->push_back(corners[k]);
  }
}

void AddPolylines(const std::vector<std::vector<Vec3>>& polylines, double half_width,
                  double outline, const Rgb& color, std::vector<OverlayLineVertex>* out) {
  std::vector<std::vector<Vec3>> clean;
  for (const auto& p : polylines) clean.push_back(Clean(p));
  if (outline > 0) {
    for (const auto& p : clean) AddPolyline(p, half_width + outline, kOutlineColor, out);
  }
  for (const auto& p : clean) AddPolyline(p, half_width, color, out);
}

struct SpriteSize {
  double world = 0;     // (unit: m)
  double min_px = 0;
  double max_fraction = 0;  // of the screen length; 0: no limit
};

class SpriteBuilder {
 public:
  explicit SpriteBuilder(std::vector<OverlaySpriteVertex>* out) : out_(out) {}

  void Vertex(const Vec3& anchor, const Vec3& other, double ux, double uy, double px, double py,
              const SpriteSize& size, double lengths, const Rgb& color) {
    OverlaySpriteVertex v;
    Put(v.anchor, anchor);
    Put(v.other, other);
    v.offset[0] = static_cast<float>(ux);
    v.offset[1] = static_cast<float>(uy);
    v.offset[2] = static_cast<float>(px);
    v.offset[3] = static_cast<float>(py);
    v.size[0] = static_cast<float>(size.world);
    v.size[1] = static_cast<float>(size.min_px);
    v.size[2] = static_cast<float>(size.max_fraction);
    v.size[3] = static_cast<float>(lengths);
    Put(v.color, color);
    out_->push_back(v);
  }

  // A disc of radius R (SpriteSize) plus `grow` pixels.
  void Disc(const Vec3& centre, const SpriteSize& size, double grow, const Rgb& color) {
    for (int k = 0; k < kDiscSegments; ++k) {
      const double a0 = 2 * kPi * k / kDiscSegments;
      const double a1 = 2 * kPi * (k + 1) / kDiscSegments;
      const double c0 = std::cos(a0), s0 = std::sin(a0), c1 = std::cos(a1), s1 = std::sin(a1);
      Vertex(centre, centre, 0, 0, 0, 0, size, 0, color);
      Vertex(centre, centre, c0, s0, grow * c0, grow * s0, size, 0, color);
      Vertex(centre, centre, c1, s1, grow * c1, grow * s1, size, 0, color);
    }
  }

  // A band of half width `half_width` px from `origin` to the point `end_units` * R along
  // from the tip (tip = origin + vector), each end extended by `extend_*` px.
  void Shaft(const Vec3& origin, const Vec3& tip, const SpriteSize& head, double end_units,
             double half_width, double extend_origin, double extend_tip, const Rgb& color) {
    const double side[2] = {-half_width, half_width};
    for (int k : {0, 1, 2, 2, 1, 3}) {
      const bool at_tip = k >= 2;
      const double py = side[k % 2];
      if (at_tip) {
        Vertex(tip, origin, end_units, 0, extend_tip, py, head, 0, color);
      } else {
        Vertex(tip, origin, 0, 0, -extend_origin, py, head, 1, color);
      }
    }
  }

  // The arrowhead at `tip`, of length R, grown by `grow` px on every side.
  void Head(const Vec3& origin, const Vec3& tip, const SpriteSize& head, double grow,
            const Rgb& color) {
    // Counter-clockwise in the (along, across) frame: tip, left base corner, right one.
    const std::array<std::array<double, 2>, 3> corner = {
        {{0, 0}, {-1, kHeadHalfWidth}, {-1, -kHeadHalfWidth}}};
    // Outward normals of the edges corner[i] -> corner[i + 1].
    std::array<std::array<double, 2>, 3> normal{};
    for (int i = 0; i < 3; ++i) {
      const auto& p = corner[static_cast<size_t>(i)];
      const auto& q = corner[static_cast<size_t>((i + 1) % 3)];
      const double dx = q[0] - p[0], dy = q[1] - p[1], len = std::hypot(dx, dy);
      normal[static_cast<size_t>(i)] = {dy / len, -dx / len};
    }
    for (int i = 0; i < 3; ++i) {
      // Miter offset at corner i: between the edges (i - 1) and i.
      const auto& n1 = normal[static_cast<size_t>((i + 2) % 3)];
      const auto& n2 = normal[static_cast<size_t>(i)];
      const double k = grow / (1 + n1[0] * n2[0] + n1[1] * n2[1]);
      const auto& c = corner[static_cast<size_t>(i)];
      Vertex(tip, origin, c[0], c[1], k * (n1[0] + n2[0]), k * (n1[1] + n2[1]), head, 0, color);
    }
  }

 private:
  std::vector<OverlaySpriteVertex>* out_;
};

bool Listed(const std::vector<Overlay>& kinds, Overlay kind) {
  return std::find(kinds.begin(), kinds.end(), kind) != kinds.end();
}

}  // namespace

OverlayGeometry BuildOverlayGeometry(const OverlayData& data, const std::vector<Overlay>& kinds,
                                     int image_height) {
  OverlayGeometry geometry;
  Style style;
  style.scale = std::max(image_height, 1) / 720.0;

  if (Listed(kinds, Overlay::kPaths)) {
    AddPolylines(data.paths, style.Px(1.5, 1.0), style.Outline(1.0), kPathColor,
                 &geometry.lines);
  }
  if (Listed(kinds, Overlay::kTrails)) {
    AddPolylines(data.trails, style.Px(1.25, 1.0), style.Outline(1.0), kTrailColor,
                 &geometry.lines);
  }

  SpriteBuilder sprites(&geometry.sprites);
  if (Listed(kinds, Overlay::kContacts)) {
    const SpriteSize dot{0, style.Px(4.5, 2.0), 0};
    const SpriteSize none{0, 0, 0};
    const double half_width = style.Px(1.25, 1.0), outline = style.Outline(1.0);
    for (int pass = outline > 0 ? 0 : 1; pass < 2; ++pass) {
      const double grow = pass == 0 ? outline : 0;
      const Rgb& color = pass == 0 ? kOutlineColor : kContactColor;
      for (const OverlayData::Arrow& c : data.contacts) {
        if (!c.origin.allFinite() || !c.vector.allFinite()) continue;
        if (c.vector.norm() > 1e-9) {
          sprites.Shaft(c.origin, c.origin + c.vector, none, 0, half_width + grow, grow, grow,
                        color);
        }
        sprites.Disc(c.origin, dot, grow, color);
      }
    }
  }
  if (Listed(kinds, Overlay::kForces)) {
    const SpriteSize head{0, style.Px(18, 5), 0.5};
    const double half_width = style.Px(2.0, 1.0), outline = style.Outline(1.0);
    for (int pass = outline > 0 ? 0 : 1; pass < 2; ++pass) {
      const double grow = pass == 0 ? outline : 0;
      const Rgb& color = pass == 0 ? kOutlineColor : kForceColor;
      for (const OverlayData::Arrow& f : data.forces) {
        if (!f.origin.allFinite() || !f.vector.allFinite() || f.vector.norm() < 1e-9) continue;
        const Vec3 tip = f.origin + f.vector;
        sprites.Shaft(f.origin, tip, head, -kShaftIntoHead, half_width + grow, grow, 0, color);
        sprites.Head(f.origin, tip, head, grow, color);
      }
    }
  }
  if (Listed(kinds, Overlay::kTargets)) {
    const SpriteSize disc{kTargetRadius, style.Px(7, 2.5), 0};
    const double outline = style.Outline(1.5);
    for (int pass = outline > 0 ? 0 : 1; pass < 2; ++pass) {
      const double grow = pass == 0 ? outline : 0;
      const Rgb& color = pass == 0 ? kOutlineColor : kTargetColor;
      for (const Vec3& t : data.targets) {
        if (t.allFinite()) sprites.Disc(t, disc, grow, color);
      }
    }
  }
  return geometry;
}

}  // namespace guidesim::render
