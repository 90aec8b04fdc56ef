#pragma once
// CPU side of the debug overlays (the paper's Figure 1): turns an OverlayData into the
// vertices of the two overlay programs of shaders.h. No GL here. Private to lib/render.
//
// Everything is expanded in screen space by the vertex shaders, so widths are in pixels
// whatever the camera does; the geometry built here depends only on the OverlayData, the
// kinds to draw and the image height (sizes scale with it), never on the camera, so it is
// built and uploaded once per SetOverlay.
//
//   kind      colour (sRGB)        drawn as                                         depth
//   paths     amber  #ffbe00       polyline, 3 px wide at 720p, 1 px dark outline   tested
//   trails    cyan   #00e6ff       polyline, 2.5 px wide at 720p, dark outline      tested
//   contacts  green  #28e646       dot (4.5 px radius) + normal line (2.5 px wide)  on top
//   forces    red    #f01e1e       shaft (4 px) + arrowhead (18 px long)            on top
//   targets   magenta #ff00dc      disc of radius 0.08 m (at least 7 px at 720p)    on top
//
// Pixel sizes are "at 720p": multiplied by height / 720, but never below a floor that keeps
// them readable at 160x90 (lines at least 2 px wide). Tested overlays (paths, trails) are
// pulled towards the camera by a fraction of their distance, a depth bias that keeps a path
// lying on the ground visible while bodies in front still hide it.
#include <cstdint>
#include <vector>

#include "render/renderer.h"

namespace guidesim::render {

// One corner of the screen-space quad of a polyline segment A-B. `prev` and `next` are the
// neighbouring points (equal to A / B at the ends of the polyline), used for the miter join.
struct OverlayLineVertex {
  float prev[3];
  float a[3];
  float b[3];
  float next[3];
  float shape[3];  // x: 0 at A, 1 at B; y: side, -1 or +1; z: half width (px)
  float color[3];  // sRGB, 0..1
};

// A vertex of a screen-space sprite (disc, arrowhead, arrow shaft) anchored at a world
// point. The sprite's frame is "along" = the screen direction from `other` to `anchor` (the
// screen x axis when they coincide) and "across" (90 degrees counter-clockwise). With the
// size R = max(size[0] * pixels per metre at the anchor, size[1]), limited to
// size[2] * L when size[2] > 0 (L: the screen length from other to anchor), the vertex sits
// at offset[0..1] * R + offset[2..3] pixels from the anchor, minus size[3] * L along.
struct OverlaySpriteVertex {
  float anchor[3];
  float other[3];
  float offset[4];
  float size[4];
  float color[3];  // sRGB, 0..1
};

// Triangle lists, in drawing order (within each kind: all outlines, then all colours).
struct OverlayGeometry {
  std::vector<OverlayLineVertex> lines;      // paths then trails: depth tested
  std::vector<OverlaySpriteVertex> sprites;  // contacts, forces, then targets: on top
  bool empty() const { return lines.empty() && sprites.empty(); }
};

// Only the kinds listed in `kinds` are built; non-finite points are dropped.
OverlayGeometry BuildOverlayGeometry(const OverlayData& data, const std::vector<Overlay>& kinds,
                                     int image_height);

// How far (fraction of the distance) depth-tested overlays are pulled towards the camera.
inline constexpr float kOverlayDepthPull = 0.015f;

}  // namespace guidesim::render
