// Offscreen renderer on OSMesa (llvmpipe), OpenGL 3.3 core profile.
//
// Frame: (1) shadow pass: depth of the finite, visible bodies into a 2048^2 depth texture,
// orthographic from the first directional light with shadows, fitted to those bodies'
// bounding spheres; (2) main pass into a multisampled FBO: every visible body (finite ones
// first, planes last), Blinn-Phong in linear space (shaders.h), then the background
// gradient triangle on the far plane behind them; (3) the debug overlays, if any (overlay.h):
// unlit, expanded in screen space; paths and trails depth tested against the bodies
// (slightly pulled towards the camera), then contacts, forces and targets on top of
// everything; (4) blit-resolve into a single-sample FBO, glReadPixels, flip rows to top-down.
//
// Static meshes are built once in Create, all bodies in one vertex/index buffer, one draw
// range per body; a rigid frame uploads only per-body uniforms. The per-frame surfaces of a
// snapshot (FrameSnapshot::meshes) are tessellated like static meshes and streamed into a
// second vertex/index buffer pair (one VAO made once; the buffers orphaned and refilled each
// frame that has any), and drawn in place of those bodies' static ranges. Nothing depends on
// time or thread timing, so the same inputs give the same pixels (llvmpipe is deterministic,
// deps-probe.md).
//
// Threading: a Renderer is not thread-safe. Render() makes its own context current on the
// calling thread, so one Renderer may be used from any one thread at a time; use one
// Renderer per thread to render in parallel.
#include "render/renderer.h"

#include "deform/display.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/glext.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>

#include "render/camera.h"
#include "render/overlay.h"
#include "render/shaders.h"
#include "render/tessellate.h"

namespace guidesim {

RenderOptions RenderOptions::FromModel(const Model& model) {
  RenderOptions options;
  options.width = model.render.width;
  options.height = model.render.height;
  options.samples = model.render.samples;
  options.shadows = model.render.shadows;
  options.overlays = model.render.overlay;
  return options;
}

namespace {

using Mat4 = Eigen::Matrix4d;

constexpr int kShadowMapSize = 2048;
constexpr int kMaxLights = 8;                 // matches kMaxLights in the lit shader
constexpr double kNear = 0.05;                // camera near plane (unit: m)
constexpr double kFar = 500;                  // camera far plane, at least (unit: m)
constexpr double kShadowSoftRadius = 0.03;    // radius of the shadow filter (unit: m) ...
constexpr double kShadowMinRadiusTexels = 1.5;  // ... kept within these many texels
constexpr double kShadowMaxRadiusTexels = 4.0;

double SrgbToLinear(double c) {
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}
Vec3 LinearColor(const Color& c) {
  return Vec3(SrgbToLinear(c.r), SrgbToLinear(c.g), SrgbToLinear(c.b));
}

// cameraFromWorld looking from eye to target (OpenGL: the camera looks down -Z).
Mat4 LookAt(const Vec3& eye, const Vec3& target, const Vec3& up_hint) {
  Vec3 forward = target - eye;
  forward = forward.norm() > 1e-12 ? forward.normalized() : Vec3(0, 0, -1);
  Vec3 right = forward.cross(up_hint);
  if (right.norm() < 1e-9) {  // looking along the up vector: pick any other up
    right = forward.cross(std::abs(forward.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitZ());
  }
  right.normalize();
  const Vec3 up = right.cross(forward);
  Mat4 m = Mat4::Identity();
  m.block<1, 3>(0, 0) = right.transpose();
  m.block<1, 3>(1, 0) = up.transpose();
  m.block<1, 3>(2, 0) = -forward.transpose();
  m(0, 3) = -right.dot(eye);
  m(1, 3) = -up.dot(eye);
  m(2, 3) = forward.dot(eye);
  return m;
}

// clipFromCamera, OpenGL conventions (NDC z in [-1, 1]).
Mat4 Perspective(double fovy, double aspect, double near, double far) {
  const double f = 1.0 / std::tan(0.5 * fovy);
  Mat4 m = Mat4::Zero();
  m(0, 0) = f / aspect;
  m(1, 1) = f;
  m(2, 2) = (far + near) / (near - far);
  m(2, 3) = 2 * far * near / (near - far);
  m(3, 2) = -1;
  return m;
}

Mat4 Ortho(double left, double right, double bottom, double top, double near, double far) {
  Mat4 m = Mat4::Identity();
  m(0, 0) = 2 / (right - left);
  m(1, 1) = 2 / (top - bottom);
  m(2, 2) = -2 / (far - near);
  m(0, 3) = -(right + left) / (right - left);
  m(1, 3) = -(top + bottom) / (top - bottom);
  m(2, 3) = -(far + near) / (far - near);
  return m;
}

Mat4 WorldFromBody(const BodyPose& pose) {
  Mat4 m = Mat4::Identity();
  m.block<3, 3>(0, 0) = pose.rotation.normalized().toRotationMatrix();
  m.block<3, 1>(0, 3) = pose.position;
  return m;
}

void SetMatrix(GLint location, const Mat4& m) {
  const Eigen::Matrix4f f = m.cast<float>();  // column-major, as GL expects
  glUniformMatrix4fv(location, 1, GL_FALSE, f.data());
}
void SetVec3(GLint location, const Vec3& v) {
  glUniform3f(location, static_cast<float>(v.x()), static_cast<float>(v.y()),
              static_cast<float>(v.z()));
}
void SetColor(GLint location, const Color& c) {
  glUniform3f(location, static_cast<float>(c.r), static_cast<float>(c.g),
              static_cast<float>(c.b));
}

Status CompileShader(GLenum type, const char* source, const char* name, GLuint* out) {
  *out = 0;
  const GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    std::array<char, 4096> log{};
    glGetShaderInfoLog(shader, static_cast<GLsizei>(log.size()), nullptr, log.data());
    glDeleteShader(shader);
    return Status::Error(std::string("compiling the ") + name + " shader failed: " + log.data());
  }
  *out = shader;
  return OkStatus();
}

Status LinkProgram(const char* vertex, const char* fragment, const char* name, GLuint* out) {
  *out = 0;
  GLuint vs = 0, fs = 0;
  if (Status s = CompileShader(GL_VERTEX_SHADER, vertex, name, &vs); !s.ok()) return s;
  if (Status s = CompileShader(GL_FRAGMENT_SHADER, fragment, name, &fs); !s.ok()) {
    glDeleteShader(vs);
    return s;
  }
  const GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = GL_FALSE;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    std::array<char, 4096> log{};
    glGetProgramInfoLog(program, static_cast<GLsizei>(log.size()), nullptr, log.data());
    glDeleteProgram(program);
    return Status::Error(std::string("linking the ") + name + " program failed: " + log.data());
  }
  *out = program;
  return OkStatus();
}

std::string GlErrorText(GLenum code) {
  switch (code) {
    case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
    case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
    case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
    default: return "GL error " + std::to_string(code);
  }
}

// Reports (and clears) pending GL errors.
Status CheckGl(const char* what) {
  const GLenum code = glGetError();
  if (code == GL_NO_ERROR) return OkStatus();
  while (glGetError() != GL_NO_ERROR) {
  }
  return Status::Error(std::string(what) + ": " + GlErrorText(code));
}

// The bounding sphere of mesh->vertices[first_vertex..]: about the centre of their bounding
// box (radius 0 when there are none).
void BoundingSphere(const render::TriangleMesh& mesh, size_t first_vertex, Vec3* centre,
                    double* radius) {
  *centre = Vec3::Zero();
  *radius = 0;
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (size_t v = first_vertex; v < mesh.vertices.size(); ++v) {
    const float* p = mesh.vertices[v].position;
    const Vec3 q(p[0], p[1], p[2]);
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  if (first_vertex < mesh.vertices.size()) {
    *centre = 0.5 * (lo + hi);
    for (size_t v = first_vertex; v < mesh.vertices.size(); ++v) {
      const float* p = mesh.vertices[v].position;
      *radius = std::max(*radius, (Vec3(p[0], p[1], p[2]) - *centre).norm());
    }
  }
}

// Uploads `bytes` into the buffer bound to `target`, orphaning its storage first (a fresh
// store of the same size, so the driver never waits for the previous frame's draws and can
// reuse the old one), growing it to twice its size only when `bytes` outgrows it.
void StreamBuffer(GLenum target, size_t bytes, const void* data, size_t* capacity) {
  if (bytes > *capacity) *capacity = std::max<size_t>(2 * *capacity, std::max<size_t>(bytes, 4096));
  glBufferData(target, static_cast<GLsizeiptr>(*capacity), nullptr, GL_STREAM_DRAW);
  glBufferSubData(target, 0, static_cast<GLsizeiptr>(bytes), data);
}

// One body's range in the shared index buffer, and what it is drawn with.
struct Part {
  int body = 0;
  GLsizei first_index = 0;
  GLsizei index_count = 0;
  bool infinite = false;      // contains a plane: drawn, but neither casts nor bounds shadows
  bool is_static = false;
  Vec3 bound_centre{0, 0, 0};  // bounding sphere in the body frame (unit: m)
  double bound_radius = 0;
  Vec3 color{0, 0, 0};        // linear
  Vec3 checker_color{0, 0, 0};
  bool checker = false;
  double checker_size = 1;
  double specular = 0;
  double shininess = 1;
};

// What one body is drawn with this frame: its static range, or its streamed surface.
struct DrawItem {
  const Part* part = nullptr;   // the body and its material
  bool streamed = false;        // in the stream buffers (else the static ones)
  GLsizei first_index = 0;
  GLsizei index_count = 0;
  bool infinite = false;
  Vec3 bound_centre{0, 0, 0};
  double bound_radius = 0;
};

struct LitUniforms {
  GLint world_from_body, clip_from_world, light_count, light_is_point, light_radiance,
      light_vector, ambient, shadow_light, shadow_map, shadow_from_world, shadow_normal_offset,
      shadow_kernel_radius, camera_position, base_color, checker_color, checker, checker_size,
      checker_from_world, specular, shininess, background_top, background_bottom,
      viewport_height, fog_range;
};

struct OverlayUniforms {
  GLint clip_from_world, camera_position, depth_pull, viewport, pixels_per_metre;
};

class OsMesaRenderer final : public Renderer {
 public:
  OsMesaRenderer(const Model& model, const RenderOptions& options)
      : model_(model), options_(options), camera_(model) {}
  ~OsMesaRenderer() override;
  OsMesaRenderer(const OsMesaRenderer&) = delete;
  OsMesaRenderer& operator=(const OsMesaRenderer&) = delete;

  Status Init();
  Status Render(const FrameSnapshot& frame, Image* out) override;
  void SetOverlay(const OverlayData& overlay) override;
  void AdvanceCamera(const FrameSnapshot& frame) override {
    NoteFrameOrder(frame);
    camera_.Advance(frame.poses);
  }

 private:
  Status MakeCurrent();
  Status BuildMeshes();
  Status BuildPrograms();
  Status BuildFramebuffers();
  void SetLights();
  // A camera that follows a body with smoothing needs every frame in order: remembers the
  // first frame out of order, which the next Render reports.
  void NoteFrameOrder(const FrameSnapshot& frame);
  // Checks frame.meshes, tessellates and streams them, and fills items_ in drawing order.
  Status PrepareFrame(const FrameSnapshot& frame);
  // Fits the shadow frustum to the visible finite bodies and fills the depth map. Returns
  // false when nothing casts a shadow this frame.
  bool ShadowPass(const std::vector<BodyPose>& poses, Mat4* shadow_from_world,
                  double* texel_size);
  // Uploads the pending overlay geometry (once per SetOverlay).
  void UploadOverlay();
  // Draws the overlays into the bound framebuffer over the finished scene.
  void DrawOverlay(const Mat4& clip_from_world, const Vec3& camera_position,
                   double pixels_per_metre);

  const Model& model_;
  RenderOptions options_;
  CameraRig camera_;  // advanced once per frame, by Render or AdvanceCamera
  OSMesaContext context_ = nullptr;
  std::vector<std::uint8_t> context_buffer_;  // OSMesa's own (unused) colour buffer
  std::vector<Part> parts_;
  std::vector<const Part*> draw_order_;      // finite bodies first, planes last (the depth
                                             // test then skips the plane under them)
  std::vector<DrawItem> items_;              // this frame's, in drawing order (the same rule)
  bool smoothed_camera_ = false;             // the rig depends on every earlier frame
  Status order_error_;                       // sticky: a frame given out of order
  render::TriangleMesh stream_mesh_;         // this frame's surfaces (kept for its capacity)
  Vec3 plane_centre_{0, 0, 0};
  double plane_half_size_ = 100;
  int shadow_light_ = -1;                    // index into the GL light arrays
  Vec3 shadow_light_direction_{0, -1, 0};    // the way the shadow light travels

  GLuint vao_ = 0, vbo_ = 0, ibo_ = 0, empty_vao_ = 0;
  GLuint stream_vao_ = 0, stream_vbo_ = 0, stream_ibo_ = 0;   // made at the first surface
  size_t stream_vertex_bytes_ = 0, stream_index_bytes_ = 0;   // allocated buffer sizes
  GLuint lit_program_ = 0, depth_program_ = 0, background_program_ = 0;
  LitUniforms lit_{};
  GLint depth_world_from_body_ = -1, depth_clip_from_world_ = -1;
  GLint bg_top_ = -1, bg_bottom_ = -1, bg_viewport_height_ = -1;
  GLuint msaa_fbo_ = 0, msaa_color_ = 0, msaa_depth_ = 0;
  GLuint resolve_fbo_ = 0, resolve_color_ = 0, resolve_depth_ = 0;
  GLuint shadow_fbo_ = 0, shadow_texture_ = 0;
  std::vector<std::uint8_t> readback_;

  GLuint overlay_line_program_ = 0, overlay_sprite_program_ = 0;
  OverlayUniforms overlay_line_{}, overlay_sprite_{};
  GLuint overlay_line_vao_ = 0, overlay_line_vbo_ = 0;
  GLuint overlay_sprite_vao_ = 0, overlay_sprite_vbo_ = 0;
  render::OverlayGeometry overlay_;          // built by SetOverlay, uploaded by Render
  bool overlay_dirty_ = false;
  GLsizei overlay_line_count_ = 0, overlay_sprite_count_ = 0;  // uploaded vertices
  size_t overlay_line_bytes_ = 0, overlay_sprite_bytes_ = 0;    // allocated buffer sizes
};

OsMesaRenderer::~OsMesaRenderer() {
  if (context_ == nullptr) return;
  if (MakeCurrent().ok()) {
    const GLuint buffers[] = {vbo_,        ibo_,        overlay_line_vbo_, overlay_sprite_vbo_,
                              stream_vbo_, stream_ibo_};
    glDeleteBuffers(6, buffers);
    const GLuint arrays[] = {vao_, empty_vao_, overlay_line_vao_, overlay_sprite_vao_,
                             stream_vao_};
    glDeleteVertexArrays(5, arrays);
    glDeleteProgram(overlay_line_program_);
    glDeleteProgram(overlay_sprite_program_);
    glDeleteProgram(lit_program_);
    glDeleteProgram(depth_program_);
    glDeleteProgram(background_program_);
    const GLuint fbos[] = {msaa_fbo_, resolve_fbo_, shadow_fbo_};
    glDeleteFramebuffers(3, fbos);
    const GLuint rbos[] = {msaa_color_, msaa_depth_, resolve_color_, resolve_depth_};
    glDeleteRenderbuffers(4, rbos);
    glDeleteTextures(1, &shadow_texture_);
  }
  OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
  OSMesaDestroyContext(context_);
}

Status OsMesaRenderer::MakeCurrent() {
  if (OSMesaGetCurrentContext() == context_) return OkStatus();
  constexpr int kSize = 16;  // we draw into our own FBOs; this buffer only satisfies OSMesa
  context_buffer_.resize(kSize * kSize * 4);
  if (!OSMesaMakeCurrent(context_, context_buffer_.data(), GL_UNSIGNED_BYTE, kSize, kSize)) {
    return Status::Error("OSMesaMakeCurrent failed");
  }
  return OkStatus();
}

Status OsMesaRenderer::Init() {
  if (options_.width < 1 || options_.height < 1 || options_.width > 8192 ||
      options_.height > 8192) {
    return Status::Error("render size " + std::to_string(options_.width) + "x" +
                         std::to_string(options_.height) + " is outside 1..8192");
  }
  if (options_.samples != 1 && options_.samples != 2 && options_.samples != 4) {
    return Status::Error("render samples must be 1, 2 or 4, not " +
                         std::to_string(options_.samples));
  }
  const Camera& camera = model_.camera;
  smoothed_camera_ = camera.follow_moves && camera.follow_smoothing > 0 &&
                     camera.follow_index >= 0 &&
                     camera.follow_index < static_cast<int>(model_.bodies.size());
  const int attributes[] = {OSMESA_FORMAT, OSMESA_RGBA,
                            OSMESA_DEPTH_BITS, 0,
                            OSMESA_STENCIL_BITS, 0,
                            OSMESA_ACCUM_BITS, 0,
                            OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION, 3,
                            OSMESA_CONTEXT_MINOR_VERSION, 3,
                            0};
  context_ = OSMesaCreateContextAttribs(attributes, nullptr);
  if (context_ == nullptr) {
    return Status::Error("OSMesaCreateContextAttribs failed (OpenGL 3.3 core profile)");
  }
  if (Status s = MakeCurrent(); !s.ok()) return s;
  while (glGetError() != GL_NO_ERROR) {
  }
  if (Status s = BuildMeshes(); !s.ok()) return s;
  if (Status s = BuildPrograms(); !s.ok()) return s;
  if (Status s = BuildFramebuffers(); !s.ok()) return s;
  SetLights();
  return CheckGl("setting up the renderer");
}

Status OsMesaRenderer::BuildMeshes() {
  // Planes are drawn as a square centred where the camera looks at t = 0.
  const Camera& camera = model_.camera;
  plane_centre_ = camera.look_at;
  if (camera.follow_index >= 0 && camera.follow_index < static_cast<int>(model_.bodies.size())) {
    plane_centre_ = model_.bodies[camera.follow_index].position;
  }
  render::TessellationParams params;
  plane_half_size_ = params.plane_half_size;
  render::TriangleMesh mesh;
  const Material default_material;
  for (size_t i = 0; i < model_.bodies.size(); ++i) {
    const Body& body = model_.bodies[i];
    Part part;
    part.body = static_cast<int>(i);
    part.is_static = body.is_static;
    const size_t first_vertex = mesh.vertices.size();
    part.first_index = static_cast<GLsizei>(mesh.indices.size());
    const Vec3 centre_in_body = body.rotation.conjugate() * (plane_centre_ - body.position);
    Status shape_status;
    if (body.visual) {
      // Render-only geometry, placed in the body frame, drawn instead of the shape.
      const Visual& visual = *body.visual;
      if (visual.mesh.triangles && !visual.mesh.triangles->triangles.empty()) {
        render::AppendTriMesh(*visual.mesh.triangles, visual.rotation, visual.position, params,
                              &mesh);
      } else {
        shape_status = Status::Error("visual mesh '" + visual.mesh.file +
                                     "' has no triangles (its file was not loaded)");
      }
    } else if (body.deformable) {
      // The rest surface of the flesh (a rounded box for a box): the very mesh the frames
      // deform (FrameSnapshot::meshes), so a body that starts or stops touching never pops.
      const deform::Flesh flesh = deform::FleshOf(body.shape, *body.deformable);
      render::AppendTriMesh(deform::MakeDisplayMesh(flesh, deform::kSceneDisplayDetail).rest,
                            Quat::Identity(), Vec3::Zero(), params, &mesh);
    } else {
      shape_status = render::AppendShape(body.shape, Quat::Identity(), Vec3::Zero(),
                                         centre_in_body, params, &mesh, &part.infinite);
    }
    if (!shape_status.ok()) return shape_status.Prefixed("body '" + body.name + "': ");
    part.index_count = static_cast<GLsizei>(mesh.indices.size()) - part.first_index;
    BoundingSphere(mesh, first_vertex, &part.bound_centre, &part.bound_radius);
    const bool has_material =
        body.material >= 0 && body.material < static_cast<int>(model_.materials.size());
    const Material& material = has_material ? model_.materials[body.material] : default_material;
    part.color = LinearColor(material.color);
    part.checker_color = LinearColor(material.checker_color);
    part.checker = material.checker;
    part.checker_size = material.checker_size > 0 ? material.checker_size : 1.0;
    part.specular = material.specular;
    part.shininess = std::max(material.shininess, 1e-3);
    parts_.push_back(part);
  }
  for (const Part& part : parts_) {
    if (!part.infinite) draw_order_.push_back(&part);
  }
  for (const Part& part : parts_) {
    if (part.infinite) draw_order_.push_back(&part);
  }

  glGenVertexArrays(1, &vao_);
  glGenVertexArrays(1, &empty_vao_);
  glBindVertexArray(vao_);
  glGenBuffers(1, &vbo_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glBufferData(GL_ARRAY_BUFFER,
               static_cast<GLsizeiptr>(mesh.vertices.size() * sizeof(render::Vertex)),
               mesh.vertices.data(), GL_STATIC_DRAW);
  glGenBuffers(1, &ibo_);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER,
               static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(std::uint32_t)),
               mesh.indices.data(), GL_STATIC_DRAW);
  constexpr GLsizei kStride = sizeof(render::Vertex);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, kStride, nullptr);
  glEnableVertexAttribArray(1);
  // GL takes the attribute's byte offset into the bound buffer as a pointer.
  const void* normal_offset = reinterpret_cast<const void*>(offsetof(render::Vertex, normal));
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, kStride, normal_offset);
  glBindVertexArray(0);
  return CheckGl("uploading meshes");
}

Status OsMesaRenderer::BuildPrograms() {
  const std::string line_vs = render::OverlayVertexShader(render::kOverlayLineVertexMain);
  const std::string sprite_vs = render::OverlayVertexShader(render::kOverlaySpriteVertexMain);
  const struct {
    const char* vertex;
    const char* fragment;
    const char* name;
    GLuint* program;
  } programs[] = {
      {render::kLitVertexShader, render::kLitFragmentShader, "lit", &lit_program_},
      {render::kDepthVertexShader, render::kDepthFragmentShader, "depth", &depth_program_},
      {render::kBackgroundVertexShader, render::kBackgroundFragmentShader, "background",
       &background_program_},
      {line_vs.c_str(), render::kOverlayFragmentShader, "overlay line", &overlay_line_program_},
      {sprite_vs.c_str(), render::kOverlayFragmentShader, "overlay sprite",
       &overlay_sprite_program_},
  };
  for (const auto& p : programs) {
    if (Status s = LinkProgram(p.vertex, p.fragment, p.name, p.program); !s.ok()) return s;
  }
  for (auto [program, uniforms] : {std::pair{overlay_line_program_, &overlay_line_},
                                   std::pair{overlay_sprite_program_, &overlay_sprite_}}) {
    *uniforms = OverlayUniforms{glGetUniformLocation(program, "uClipFromWorld"),
                                glGetUniformLocation(program, "uCameraPosition"),
                                glGetUniformLocation(program, "uDepthPull"),
                                glGetUniformLocation(program, "uViewport"),
                                glGetUniformLocation(program, "uPixelsPerMetre")};
  }

  const GLuint p = lit_program_;
  auto u = [p](const char* name) { return glGetUniformLocation(p, name); };
  lit_ = LitUniforms{u("uWorldFromBody"),   u("uClipFromWorld"),       u("uLightCount"),
                     u("uLightIsPoint"),    u("uLightRadiance"),       u("uLightVector"),
                     u("uAmbient"),         u("uShadowLight"),         u("uShadowMap"),
                     u("uShadowFromWorld"), u("uShadowNormalOffset"),  u("uShadowKernelRadius"),
                     u("uCameraPosition"),  u("uBaseColor"),           u("uCheckerColor"),
                     u("uChecker"),         u("uCheckerSize"),         u("uCheckerFromWorld"),
                     u("uSpecular"),        u("uShininess"),           u("uBackgroundTop"),
                     u("uBackgroundBottom"), u("uViewportHeight"),     u("uFogRange")};
  depth_world_from_body_ = glGetUniformLocation(depth_program_, "uWorldFromBody");
  depth_clip_from_world_ = glGetUniformLocation(depth_program_, "uClipFromWorld");
  bg_top_ = glGetUniformLocation(background_program_, "uBackgroundTop");
  bg_bottom_ = glGetUniformLocation(background_program_, "uBackgroundBottom");
  bg_viewport_height_ = glGetUniformLocation(background_program_, "uViewportHeight");
  return CheckGl("building shader programs");
}

Status OsMesaRenderer::BuildFramebuffers() {
  const int w = options_.width, h = options_.height;
  GLint max_samples = 1;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  const int samples = std::min(options_.samples, std::max(1, max_samples));
  auto complete = [](const char* what) {
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status == GL_FRAMEBUFFER_COMPLETE) return OkStatus();
    return Status::Error(std::string(what) + " framebuffer is incomplete (status " +
                         std::to_string(status) + ")");
  };

  glGenFramebuffers(1, &resolve_fbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo_);
  glGenRenderbuffers(1, &resolve_color_);
  glBindRenderbuffer(GL_RENDERBUFFER, resolve_color_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolve_color_);
  if (samples == 1) {  // drawn into directly
    glGenRenderbuffers(1, &resolve_depth_);
    glBindRenderbuffer(GL_RENDERBUFFER, resolve_depth_);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                              resolve_depth_);
  }
  if (Status s = complete("the resolve"); !s.ok()) return s;

  if (samples > 1) {
    glGenFramebuffers(1, &msaa_fbo_);
    glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo_);
    glGenRenderbuffers(1, &msaa_color_);
    glBindRenderbuffer(GL_RENDERBUFFER, msaa_color_);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, msaa_color_);
    glGenRenderbuffers(1, &msaa_depth_);
    glBindRenderbuffer(GL_RENDERBUFFER, msaa_depth_);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, msaa_depth_);
    if (Status s = complete("the multisampled"); !s.ok()) return s;
  }

  // The shadow light: the first directional light with shadows.
  if (options_.shadows) {
    int index = 0;
    for (const Light& light : model_.lights) {
      if (light.type == LightType::kAmbient) continue;
      if (index >= kMaxLights) break;
      if (light.type == LightType::kDirectional && light.shadows &&
          light.direction.norm() > 1e-12) {
        shadow_light_ = index;
        shadow_light_direction_ = light.direction.normalized();
        break;
      }
      ++index;
    }
  }
  if (shadow_light_ >= 0) {
    glGenTextures(1, &shadow_texture_);
    glBindTexture(GL_TEXTURE_2D, shadow_texture_);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, kShadowMapSize, kShadowMapSize, 0,
                 GL_DEPTH_COMPONENT, GL_UNSIGNED_INT, nullptr);
    // Linear filtering with depth comparison: hardware 2x2 percentage-closer filtering.
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
    glGenFramebuffers(1, &shadow_fbo_);
    glBindFramebuffer(GL_FRAMEBUFFER, shadow_fbo_);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, shadow_texture_, 0);
    glDrawBuffer(GL_NONE);
    glReadBuffer(GL_NONE);
    if (Status s = complete("the shadow map"); !s.ok()) return s;
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  readback_.resize(static_cast<size_t>(w) * h * 4);
  return CheckGl("creating framebuffers");
}

void OsMesaRenderer::SetLights() {
  Vec3 ambient(0, 0, 0);
  std::array<GLint, kMaxLights> is_point{};
  std::array<float, 3 * kMaxLights> radiance{}, vector{};
  int count = 0;
  for (const Light& light : model_.lights) {
    const Vec3 r = LinearColor(light.color) * light.intensity;
    if (light.type == LightType::kAmbient) {
      ambient += r;
      continue;
    }
    if (count >= kMaxLights) continue;
    Vec3 v;
    if (light.type == LightType::kPoint) {
      is_point[count] = 1;
      v = light.position;
    } else {
      const double n = light.direction.norm();
      v = n > 1e-12 ? Vec3(-light.direction / n) : Vec3(0, 1, 0);  // towards the light
    }
    for (int k = 0; k < 3; ++k) {
      radiance[3 * count + k] = static_cast<float>(r[k]);
      vector[3 * count + k] = static_cast<float>(v[k]);
    }
    ++count;
  }
  glUseProgram(lit_program_);
  glUniform1i(lit_.light_count, count);
  glUniform1iv(lit_.light_is_point, kMaxLights, is_point.data());
  glUniform3fv(lit_.light_radiance, kMaxLights, radiance.data());
  glUniform3fv(lit_.light_vector, kMaxLights, vector.data());
  SetVec3(lit_.ambient, ambient);
  glUniform1i(lit_.shadow_map, 0);
  SetColor(lit_.background_top, model_.render.background_top);
  SetColor(lit_.background_bottom, model_.render.background_bottom);
  glUniform1f(lit_.viewport_height, static_cast<float>(options_.height));
  glUseProgram(background_program_);
  SetColor(bg_top_, model_.render.background_top);
  SetColor(bg_bottom_, model_.render.background_bottom);
  glUniform1f(bg_viewport_height_, static_cast<float>(options_.height));
  glUseProgram(0);
}

bool OsMesaRenderer::ShadowPass(const std::vector<BodyPose>& poses, Mat4* shadow_from_world,
                                double* texel_size) {
  // Light view: looking along the light direction, a fixed basis so that only the fitted
  // window moves from frame to frame.
  const Vec3 forward = shadow_light_direction_;
  const Mat4 light_from_world =
      LookAt(Vec3::Zero(), forward, std::abs(forward.y()) < 0.99 ? Vec3::UnitY() : Vec3::UnitZ());
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  bool any = false;
  // items_ holds the finite bodies first, in body order.
  for (const DrawItem& item : items_) {
    const BodyPose& pose = poses[item.part->body];
    if (!pose.visible || item.infinite || item.index_count == 0) continue;
    const Vec3 world_centre = pose.rotation.normalized() * item.bound_centre + pose.position;
    const Vec3 c = (light_from_world * world_centre.homogeneous()).head<3>();
    lo = lo.cwiseMin(c - Vec3::Constant(item.bound_radius));
    hi = hi.cwiseMax(c + Vec3::Constant(item.bound_radius));
    any = true;
  }
  if (!any) return false;

  // A square window, its edge rounded up to 1/8 of a power of two and its centre snapped to
  // whole texels, so a slowly changing scene does not make the shadow edges crawl.
  double size = std::max({hi.x() - lo.x(), hi.y() - lo.y(), 1e-3}) * 1.02;
  const double step = std::exp2(std::floor(std::log2(size))) / 8;
  size = std::ceil(size / step) * step;
  const double texel = size / kShadowMapSize;
  const double cx = std::round(0.5 * (lo.x() + hi.x()) / texel) * texel;
  const double cy = std::round(0.5 * (lo.y() + hi.y()) / texel) * texel;
  // Camera space looks down -Z: depth along the light is -z.
  const double near = -hi.z() - 0.5, far = -lo.z() + 0.5;
  const Mat4 clip_from_world =
      Ortho(cx - 0.5 * size, cx + 0.5 * size, cy - 0.5 * size, cy + 0.5 * size, near, far) *
      light_from_world;
  Mat4 uv_from_clip = Mat4::Identity();
  uv_from_clip.block<3, 3>(0, 0) *= 0.5;
  uv_from_clip.block<3, 1>(0, 3) = Vec3::Constant(0.5);
  *shadow_from_world = uv_from_clip * clip_from_world;
  *texel_size = texel;

  glBindFramebuffer(GL_FRAMEBUFFER, shadow_fbo_);
  glViewport(0, 0, kShadowMapSize, kShadowMapSize);
  glEnable(GL_DEPTH_TEST);
  glDepthMask(GL_TRUE);
  glDepthFunc(GL_LESS);
  glClear(GL_DEPTH_BUFFER_BIT);
  // Back faces only, pushed away by a slope-scaled offset; depth clamp keeps casters that
  // stick out of the window's depth range.
  glEnable(GL_CULL_FACE);
  glCullFace(GL_FRONT);
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(0.0f, 1.0f);
  glEnable(GL_DEPTH_CLAMP);
  glUseProgram(depth_program_);
  SetMatrix(depth_clip_from_world_, clip_from_world);
  GLuint bound_vao = 0;
  for (const DrawItem& item : items_) {
    const BodyPose& pose = poses[item.part->body];
    if (!pose.visible || item.infinite || item.index_count == 0) continue;
    const GLuint vao = item.streamed ? stream_vao_ : vao_;
    if (vao != bound_vao) {
      glBindVertexArray(vao);
      bound_vao = vao;
    }
    SetMatrix(depth_world_from_body_, WorldFromBody(pose));
    glDrawElements(GL_TRIANGLES, item.index_count, GL_UNSIGNED_INT,
                   reinterpret_cast<const void*>(sizeof(std::uint32_t) * item.first_index));
  }
  glDisable(GL_DEPTH_CLAMP);
  glDisable(GL_POLYGON_OFFSET_FILL);
  glCullFace(GL_BACK);
  return true;
}

void OsMesaRenderer::NoteFrameOrder(const FrameSnapshot& frame) {
  if (!smoothed_camera_ || !order_error_.ok()) return;
  const std::int64_t expected = static_cast<std::int64_t>(camera_.frame()) + 1;
  if (frame.frame != expected) {
    order_error_ = Status::Error(
        "the renderer got frame " + std::to_string(frame.frame) + " where frame " +
        std::to_string(expected) +
        " was due: a camera that follows a body with smoothing must see every frame from 0, "
        "in order (the frames not drawn through AdvanceCamera)");
  }
}

Status OsMesaRenderer::PrepareFrame(const FrameSnapshot& frame) {
  const std::string at = "frame " + std::to_string(frame.frame) + ": ";
  const int bodies = static_cast<int>(model_.bodies.size());
  // The totals first: cheap, and a limit past which the checks below would take long.
  size_t triangles = 0, vertices = 0;
  for (const BodyMesh& m : frame.meshes) {
    triangles += m.mesh.triangles.size();
    vertices += m.mesh.vertices.size();
  }
  if (triangles > kMaxFrameMeshTriangles || vertices > kMaxFrameMeshVertices) {
    const bool too_many_triangles = triangles > kMaxFrameMeshTriangles;
    return Status::Error(
        at + "the per-frame meshes hold " +
        std::to_string(too_many_triangles ? triangles : vertices) +
        (too_many_triangles ? " triangles" : " vertices") + " in all; the limit is " +
        std::to_string(too_many_triangles ? kMaxFrameMeshTriangles : kMaxFrameMeshVertices));
  }
  int previous = -1;
  for (const BodyMesh& m : frame.meshes) {
    if (m.body < 0 || m.body >= bodies) {
      return Status::Error(at + "a per-frame mesh names body " + std::to_string(m.body) +
                           ", but the scene has " + std::to_string(bodies) + " bodies");
    }
    const std::string name = "body '" + model_.bodies[static_cast<size_t>(m.body)].name + "'";
    if (m.body == previous) return Status::Error(at + name + " has two per-frame meshes");
    if (m.body < previous) {
      return Status::Error(at + "the per-frame meshes are not in body order (" + name +
                           " after body '" +
                           model_.bodies[static_cast<size_t>(previous)].name + "')");
    }
    previous = m.body;
    if (Status s = render::CheckTriMesh(m.mesh); !s.ok()) {
      return s.Prefixed(at + name + ": per-frame mesh: ");
    }
  }

  items_.clear();
  if (frame.meshes.empty()) {
    for (const Part* part : draw_order_) {
      items_.push_back({part, false, part->first_index, part->index_count, part->infinite,
                        part->bound_centre, part->bound_radius});
    }
    return OkStatus();
  }

  // Tessellated as static meshes are, in the body frame; streamed into the second buffers.
  const render::TessellationParams params;
  stream_mesh_.vertices.clear();
  stream_mesh_.indices.clear();
  std::vector<DrawItem> by_body(parts_.size());
  for (size_t i = 0; i < parts_.size(); ++i) {
    const Part& part = parts_[i];
    by_body[i] = {&part, false, part.first_index, part.index_count, part.infinite,
                  part.bound_centre, part.bound_radius};
  }
  for (const BodyMesh& m : frame.meshes) {
    DrawItem& item = by_body[static_cast<size_t>(m.body)];
    const size_t first_vertex = stream_mesh_.vertices.size();
    item.streamed = true;
    item.infinite = false;
    item.first_index = static_cast<GLsizei>(stream_mesh_.indices.size());
    render::AppendTriMesh(m.mesh, Quat::Identity(), Vec3::Zero(), params, &stream_mesh_);
    item.index_count = static_cast<GLsizei>(stream_mesh_.indices.size()) - item.first_index;
    BoundingSphere(stream_mesh_, first_vertex, &item.bound_centre, &item.bound_radius);
  }
  for (const DrawItem& item : by_body) {
    if (!item.infinite) items_.push_back(item);
  }
  for (const DrawItem& item : by_body) {
    if (item.infinite) items_.push_back(item);
  }

  if (stream_vao_ == 0) {
    glGenVertexArrays(1, &stream_vao_);
    glGenBuffers(1, &stream_vbo_);
    glGenBuffers(1, &stream_ibo_);
    glBindVertexArray(stream_vao_);
    glBindBuffer(GL_ARRAY_BUFFER, stream_vbo_);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, stream_ibo_);  // kept by the VAO
    constexpr GLsizei kStride = sizeof(render::Vertex);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, kStride, nullptr);
    glEnableVertexAttribArray(1);
    const void* normal_offset = reinterpret_cast<const void*>(offsetof(render::Vertex, normal));
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, kStride, normal_offset);
  }
  glBindVertexArray(stream_vao_);
  glBindBuffer(GL_ARRAY_BUFFER, stream_vbo_);
  StreamBuffer(GL_ARRAY_BUFFER, stream_mesh_.vertices.size() * sizeof(render::Vertex),
               stream_mesh_.vertices.data(), &stream_vertex_bytes_);
  StreamBuffer(GL_ELEMENT_ARRAY_BUFFER, stream_mesh_.indices.size() * sizeof(std::uint32_t),
               stream_mesh_.indices.data(), &stream_index_bytes_);
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  return CheckGl("streaming the per-frame meshes");
}

Status OsMesaRenderer::Render(const FrameSnapshot& frame, Image* out) {
  const std::vector<BodyPose>& poses = frame.poses;
  if (poses.size() != model_.bodies.size()) {
    return Status::Error("the renderer got " + std::to_string(poses.size()) +
                         " poses for " + std::to_string(model_.bodies.size()) + " bodies");
  }
  NoteFrameOrder(frame);
  if (!order_error_.ok()) return order_error_;
  if (Status s = MakeCurrent(); !s.ok()) return s;
  if (Status s = PrepareFrame(frame); !s.ok()) return s;
  const int w = options_.width, h = options_.height;

  // Camera: fixed, aimed at a followed body, or moving with it (camera.h).
  camera_.Advance(poses);
  const CameraView camera = camera_.View();
  const double far = kFar + (camera.eye - plane_centre_).norm();
  const Mat4 clip_from_world =
      Perspective(camera.fov, static_cast<double>(w) / h, kNear, far) *
      LookAt(camera.eye, camera.target, camera.up);

  // (1) Shadow map.
  Mat4 shadow_from_world = Mat4::Identity();
  double texel = 0;
  const bool shadows = shadow_light_ >= 0 && ShadowPass(poses, &shadow_from_world, &texel);

  // (2) Main pass: the bodies, then the background behind them. Clearing colour too lets
  // llvmpipe start from cleared tiles instead of loading the previous frame.
  glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo_ != 0 ? msaa_fbo_ : resolve_fbo_);
  glViewport(0, 0, w, h);
  glDepthMask(GL_TRUE);
  glClearColor(0, 0, 0, 1);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glCullFace(GL_BACK);
  glUseProgram(lit_program_);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, shadow_texture_);
  SetMatrix(lit_.clip_from_world, clip_from_world);
  SetVec3(lit_.camera_position, camera.eye);
  glUniform1i(lit_.shadow_light, shadows ? shadow_light_ : -1);
  SetMatrix(lit_.shadow_from_world, shadow_from_world);
  glUniform1f(lit_.shadow_normal_offset, static_cast<float>(1.5 * texel));
  const double kernel = std::clamp(kShadowSoftRadius / std::max(texel, 1e-12),
                                   kShadowMinRadiusTexels, kShadowMaxRadiusTexels);
  glUniform1f(lit_.shadow_kernel_radius, static_cast<float>(kernel / kShadowMapSize));
  // Fog fades the plane squares into the background before their far edge shows.
  const double edge = plane_half_size_ - (camera.eye - plane_centre_).norm();
  const float fog_start = static_cast<float>(std::max(0.3 * plane_half_size_, 0.35 * edge));
  const float fog_end = static_cast<float>(std::max(0.9 * edge, fog_start + 1.0));
  GLuint bound_vao = 0;
  for (const DrawItem& item : items_) {
    const Part& part = *item.part;
    const BodyPose& pose = poses[part.body];
    if (!pose.visible || item.index_count == 0) continue;
    const GLuint vao = item.streamed ? stream_vao_ : vao_;
    if (vao != bound_vao) {
      glBindVertexArray(vao);
      bound_vao = vao;
    }
    const Mat4 world_from_body = WorldFromBody(pose);
    SetMatrix(lit_.world_from_body, world_from_body);
    // Static bodies carry the checkerboard in world axes, moving ones in their own frame
    // (so it does not slide over them).
    SetMatrix(lit_.checker_from_world,
              part.is_static ? Mat4::Identity() : Mat4(world_from_body.inverse()));
    SetVec3(lit_.base_color, part.color);
    SetVec3(lit_.checker_color, part.checker_color);
    glUniform1i(lit_.checker, part.checker ? 1 : 0);
    glUniform1f(lit_.checker_size, static_cast<float>(part.checker_size));
    glUniform1f(lit_.specular, static_cast<float>(part.specular));
    glUniform1f(lit_.shininess, static_cast<float>(part.shininess));
    glUniform2f(lit_.fog_range, item.infinite ? fog_start : 0.f, item.infinite ? fog_end : 0.f);
    // Closed meshes cull their back faces; planes are drawn from both sides.
    if (item.infinite) {
      glDisable(GL_CULL_FACE);
    } else {
      glEnable(GL_CULL_FACE);
    }
    glDrawElements(GL_TRIANGLES, item.index_count, GL_UNSIGNED_INT,
                   reinterpret_cast<const void*>(sizeof(std::uint32_t) * item.first_index));
  }
  // The background triangle lies on the far plane: drawn last with LEQUAL, it fills only
  // the pixels no body covered.
  glDisable(GL_CULL_FACE);
  glDepthFunc(GL_LEQUAL);
  glDepthMask(GL_FALSE);
  glUseProgram(background_program_);
  glBindVertexArray(empty_vao_);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glDepthMask(GL_TRUE);
  glDepthFunc(GL_LESS);
  glBindVertexArray(0);

  // (3) Overlays.
  if (overlay_dirty_) UploadOverlay();
  if (overlay_line_count_ > 0 || overlay_sprite_count_ > 0) {
    const double pixels_per_metre = 0.5 * h / std::tan(0.5 * camera.fov);
    DrawOverlay(clip_from_world, camera.eye, pixels_per_metre);
  }

  // (4) Resolve and read back (GL rows run bottom-up).
  if (msaa_fbo_ != 0) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, msaa_fbo_);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo_);
    glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }
  glBindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fbo_);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, readback_.data());
  if (Status s = CheckGl("rendering a frame"); !s.ok()) return s;
  if (out->width != w || out->height != h ||
      out->rgb.size() != static_cast<size_t>(w) * static_cast<size_t>(h) * 3) {
    *out = Image(w, h);  // also after the caller moved the last frame's pixels away
  }
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* src = readback_.data() + static_cast<size_t>(h - 1 - y) * w * 4;
    std::uint8_t* dst = out->Pixel(0, y);
    for (int x = 0; x < w; ++x) {
      dst[3 * x + 0] = src[4 * x + 0];
      dst[3 * x + 1] = src[4 * x + 1];
      dst[3 * x + 2] = src[4 * x + 2];
    }
  }
  return OkStatus();
}

void OsMesaRenderer::SetOverlay(const OverlayData& overlay) {
  overlay_ = render::BuildOverlayGeometry(overlay, options_.overlays, options_.height);
  overlay_dirty_ = true;
}

// Uploads `bytes` into the bound array buffer, reallocating only when it outgrows the buffer
// (to twice the size). A trail grows every frame; reallocating it every frame made llvmpipe
// keep the old storage around, and memory grew with the frame count (90 MB over 1000 frames).
void UploadGrowing(size_t bytes, const void* data, size_t* capacity) {
  if (bytes > *capacity) {
    *capacity = std::max<size_t>(2 * *capacity, std::max<size_t>(bytes, 4096));
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(*capacity), nullptr, GL_DYNAMIC_DRAW);
  }
  glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(bytes), data);
}

void OsMesaRenderer::UploadOverlay() {
  overlay_dirty_ = false;
  overlay_line_count_ = static_cast<GLsizei>(overlay_.lines.size());
  overlay_sprite_count_ = static_cast<GLsizei>(overlay_.sprites.size());
  if (overlay_line_count_ > 0) {
    using V = render::OverlayLineVertex;
    if (overlay_line_vao_ == 0) {
      glGenVertexArrays(1, &overlay_line_vao_);
      glGenBuffers(1, &overlay_line_vbo_);
      glBindVertexArray(overlay_line_vao_);
      glBindBuffer(GL_ARRAY_BUFFER, overlay_line_vbo_);
      constexpr GLsizei kStride = sizeof(V);
      const size_t offsets[] = {offsetof(V, prev), offsetof(V, a),     offsetof(V, b),
                                offsetof(V, next), offsetof(V, shape), offsetof(V, color)};
      for (GLuint i = 0; i < 6; ++i) {
        glEnableVertexAttribArray(i);
        // GL takes the attribute's byte offset into the bound buffer as a pointer.
        glVertexAttribPointer(i, 3, GL_FLOAT, GL_FALSE, kStride,
                              reinterpret_cast<const void*>(offsets[i]));
      }
    }
    glBindBuffer(GL_ARRAY_BUFFER, overlay_line_vbo_);
    UploadGrowing(overlay_.lines.size() * sizeof(V), overlay_.lines.data(), &overlay_line_bytes_);
  }
  if (overlay_sprite_count_ > 0) {
    using V = render::OverlaySpriteVertex;
    if (overlay_sprite_vao_ == 0) {
      glGenVertexArrays(1, &overlay_sprite_vao_);
      glGenBuffers(1, &overlay_sprite_vbo_);
      glBindVertexArray(overlay_sprite_vao_);
      glBindBuffer(GL_ARRAY_BUFFER, overlay_sprite_vbo_);
      constexpr GLsizei kStride = sizeof(V);
      const size_t offsets[] = {offsetof(V, anchor), offsetof(V, other), offsetof(V, offset),
                                offsetof(V, size), offsetof(V, color)};
      const GLint sizes[] = {3, 3, 4, 4, 3};
      for (GLuint i = 0; i < 5; ++i) {
        glEnableVertexAttribArray(i);
        glVertexAttribPointer(i, sizes[i], GL_FLOAT, GL_FALSE, kStride,
                              reinterpret_cast<const void*>(offsets[i]));
      }
    }
    glBindBuffer(GL_ARRAY_BUFFER, overlay_sprite_vbo_);
    UploadGrowing(overlay_.sprites.size() * sizeof(V), overlay_.sprites.data(),
                  &overlay_sprite_bytes_);
  }
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  // The CPU copy is no longer needed.
  overlay_ = render::OverlayGeometry{};
}

void OsMesaRenderer::DrawOverlay(const Mat4& clip_from_world, const Vec3& camera_position,
                                 double pixels_per_metre) {
  const float viewport[2] = {static_cast<float>(options_.width),
                             static_cast<float>(options_.height)};
  auto set_common = [&](const OverlayUniforms& u, float depth_pull) {
    SetMatrix(u.clip_from_world, clip_from_world);
    SetVec3(u.camera_position, camera_position);
    glUniform1f(u.depth_pull, depth_pull);
    glUniform2fv(u.viewport, 1, viewport);
    glUniform1f(u.pixels_per_metre, static_cast<float>(pixels_per_metre));
  };
  glDisable(GL_CULL_FACE);
  glDepthMask(GL_FALSE);  // overlays never hide one another by depth, only by drawing order
  if (overlay_line_count_ > 0) {
    // Paths and trails: hidden by the bodies in front of them.
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glUseProgram(overlay_line_program_);
    set_common(overlay_line_, render::kOverlayDepthPull);
    glBindVertexArray(overlay_line_vao_);
    glDrawArrays(GL_TRIANGLES, 0, overlay_line_count_);
  }
  if (overlay_sprite_count_ > 0) {
    // Contacts, forces and targets: on top, always visible.
    glDisable(GL_DEPTH_TEST);
    glUseProgram(overlay_sprite_program_);
    set_common(overlay_sprite_, 0.0f);
    glBindVertexArray(overlay_sprite_vao_);
    glDrawArrays(GL_TRIANGLES, 0, overlay_sprite_count_);
  }
  glBindVertexArray(0);
  glEnable(GL_DEPTH_TEST);
  glDepthMask(GL_TRUE);
  glDepthFunc(GL_LESS);
}

}  // namespace

Status Renderer::Create(const Model& model, const RenderOptions& options,
                        std::unique_ptr<Renderer>* out) {
  out->reset();
  auto renderer = std::make_unique<OsMesaRenderer>(model, options);
  if (Status s = renderer->Init(); !s.ok()) return s;
  *out = std::move(renderer);
  return OkStatus();
}

}  // namespace guidesim
