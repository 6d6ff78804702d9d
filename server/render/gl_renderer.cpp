// The Renderer implementation shared by both backends: GLSL 3.30, vertex buffer objects and
// vertex array objects (never client-side arrays: 5-10x slower on llvmpipe), drawn into an FBO
// and read back as RGBA.
#include <cmath>
#include <string>
#include <unordered_map>

#include "server/render/gl_api.hpp"
#include "server/render/gl_context.hpp"
#include "server/render/primitives.hpp"
#include "server/render/renderer.hpp"

namespace corniche::render {
namespace {

constexpr const char* kVertexShader = R"(#version 330
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
uniform mat4 u_mvp;
uniform mat4 u_model;
uniform mat3 u_normal;
out vec3 v_normal;
out vec3 v_world;
void main() {
  v_world = (u_model * vec4(a_position, 1.0)).xyz;
  v_normal = u_normal * a_normal;
  gl_Position = u_mvp * vec4(a_position, 1.0);
}
)";

// u_mode: 0 lit, 1 flat colour (lines), 2 lit checkerboard of 0.5 m squares (ground).
// Diffuse only: a specular term cost llvmpipe 2-3 ms of CPU per 640x480 frame.
constexpr const char* kFragmentShader = R"(#version 330
in vec3 v_normal;
in vec3 v_world;
uniform vec4 u_color;
uniform int u_mode;
uniform vec3 u_light;
out vec4 frag;
void main() {
  if (u_mode == 1) { frag = u_color; return; }
  vec3 base = u_color.rgb;
  if (u_mode == 2) {
    float c = mod(floor(v_world.x * 2.0) + floor(v_world.y * 2.0), 2.0);
    base *= mix(0.82, 1.0, c);
  }
  vec3 n = normalize(v_normal);
  if (!gl_FrontFacing) n = -n;
  float diffuse = max(dot(n, u_light), 0.0);
  frag = vec4(base * (0.35 + 0.65 * diffuse), u_color.a);
}
)";

struct GpuMesh {
  GLuint vao = 0, vbo = 0, ibo = 0;
  GLsizei count = 0;
};

class GlRenderer final : public Renderer {
 public:
  GlRenderer(std::unique_ptr<GlContext> context, int width, int height)
      : context_(std::move(context)) {
    gl_.load(*context_);
    build_program();
    box_ = upload(unit_box());
    cylinder_ = upload(unit_cylinder(24));
    sphere_ = upload(unit_sphere(12, 24));
    cone_ = upload(unit_cone(24));
    square_ = upload(unit_square());
    gl_.GenVertexArrays(1, &line_vao_);
    gl_.GenBuffers(1, &line_vbo_);
    gl_.BindVertexArray(line_vao_);
    gl_.BindBuffer(GL_ARRAY_BUFFER, line_vbo_);
    gl_.EnableVertexAttribArray(0);
    gl_.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Eigen::Vector3f), nullptr);
    gl_.BindVertexArray(0);
    resize(width, height);
  }

  ~GlRenderer() override {
    for (auto& [key, entry] : meshes_) release(entry.gpu);
    for (GpuMesh* m : {&box_, &cylinder_, &sphere_, &cone_, &square_}) release(*m);
    gl_.DeleteBuffers(1, &line_vbo_);
    gl_.DeleteVertexArrays(1, &line_vao_);
    release_framebuffer();
    gl_.DeleteProgram(program_);
  }

  void resize(int width, int height) override {
    if (width < 16 || height < 16 || width > 4096 || height > 4096)
      throw RenderError("render size " + std::to_string(width) + "x" + std::to_string(height) +
                        " outside [16, 4096]");
    release_framebuffer();
    gl_.GenFramebuffers(1, &fbo_);
    gl_.GenRenderbuffers(1, &color_rb_);
    gl_.GenRenderbuffers(1, &depth_rb_);
    gl_.BindRenderbuffer(GL_RENDERBUFFER, color_rb_);
    gl_.RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    gl_.BindRenderbuffer(GL_RENDERBUFFER, depth_rb_);
    gl_.RenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
    gl_.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
    gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_rb_);
    gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_rb_);
    if (gl_.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw RenderError(std::string(backend_name(backend())) + ": framebuffer incomplete");
    image_.width = width;
    image_.height = height;
    image_.rgba.assign(4 * static_cast<std::size_t>(width) * height, 0);
  }

  const Image& render(const DrawList& list, const Camera& camera) override {
    gl_.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
    gl_.Viewport(0, 0, image_.width, image_.height);
    gl_.ClearColor(list.background.r, list.background.g, list.background.b, 1.0f);
    gl_.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    gl_.Enable(GL_DEPTH_TEST);
    gl_.Disable(GL_CULL_FACE);
    gl_.Disable(GL_BLEND);
    gl_.DepthMask(GL_TRUE);
    gl_.UseProgram(program_);

    view_projection_ =
        camera.projection(static_cast<float>(image_.width) / image_.height) * camera.view();
    const Eigen::Vector3f eye = camera.eye();
    // A light from above and behind the camera's shoulder, so faces seen are lit.
    const Eigen::Vector3f light =
        ((eye - camera.target).normalized() + Eigen::Vector3f(0, 0, 1.5f)).normalized();
    gl_.Uniform3fv(u_light_, 1, light.data());

    // Opaque solids first, then arrows and lines, then everything translucent.
    for (const Shape& s : list.shapes)
      if (s.color.a >= 1.0f) draw_shape(s);
    for (const Arrow& a : list.arrows) draw_arrow(a);
    for (const LineStrip& l : list.lines) draw_line(l);
    gl_.Enable(GL_BLEND);
    gl_.BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    gl_.DepthMask(GL_FALSE);
    gl_.Enable(GL_POLYGON_OFFSET_FILL);
    gl_.PolygonOffset(-1.0f, -4.0f);  // footprints lie on surfaces: win the depth tie
    for (const Footprint& f : list.footprints) draw_footprint(f);
    gl_.Disable(GL_POLYGON_OFFSET_FILL);
    for (const Shape& s : list.shapes)
      if (s.color.a < 1.0f) draw_shape(s);
    gl_.DepthMask(GL_TRUE);

    gl_.PixelStorei(GL_PACK_ALIGNMENT, 1);
    gl_.ReadPixels(0, 0, image_.width, image_.height, GL_RGBA, GL_UNSIGNED_BYTE,
                   image_.rgba.data());
    return image_;
  }

  Backend backend() const override { return context_->backend(); }

  std::string gl_info() const override {
    auto str = [this](GLenum e) {
      const GLubyte* s = gl_.GetString(e);
      return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
    };
    return std::string(backend_name(backend())) + ": " + str(GL_VERSION) + " / " + str(GL_RENDERER);
  }

  std::size_t uploaded_meshes() const override { return meshes_.size(); }

 private:
  struct MeshEntry {
    std::shared_ptr<const MeshData> data;  // keeps the key's address from being reused
    GpuMesh gpu;
  };

  GLuint compile(GLenum type, const char* source) {
    const GLuint s = gl_.CreateShader(type);
    gl_.ShaderSource(s, 1, &source, nullptr);
    gl_.CompileShader(s);
    GLint ok = 0;
    gl_.GetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      char log[1024] = {};
      gl_.GetShaderInfoLog(s, sizeof log, nullptr, log);
      gl_.DeleteShader(s);
      throw RenderError(std::string("shader compilation failed: ") + log);
    }
    return s;
  }

  void build_program() {
    const GLuint vs = compile(GL_VERTEX_SHADER, kVertexShader);
    const GLuint fs = compile(GL_FRAGMENT_SHADER, kFragmentShader);
    program_ = gl_.CreateProgram();
    gl_.AttachShader(program_, vs);
    gl_.AttachShader(program_, fs);
    gl_.LinkProgram(program_);
    gl_.DeleteShader(vs);
    gl_.DeleteShader(fs);
    GLint ok = 0;
    gl_.GetProgramiv(program_, GL_LINK_STATUS, &ok);
    if (!ok) {
      char log[1024] = {};
      gl_.GetProgramInfoLog(program_, sizeof log, nullptr, log);
      throw RenderError(std::string("shader link failed: ") + log);
    }
    u_mvp_ = gl_.GetUniformLocation(program_, "u_mvp");
    u_model_ = gl_.GetUniformLocation(program_, "u_model");
    u_normal_ = gl_.GetUniformLocation(program_, "u_normal");
    u_color_ = gl_.GetUniformLocation(program_, "u_color");
    u_mode_ = gl_.GetUniformLocation(program_, "u_mode");
    u_light_ = gl_.GetUniformLocation(program_, "u_light");
  }

  GpuMesh upload(const MeshData& m) {
    // Interleaved position + normal, then 32-bit indices: one VBO, one IBO, one VAO.
    std::vector<float> interleaved;
    interleaved.reserve(6 * m.positions.size());
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
      const Eigen::Vector3f n = i < m.normals.size() ? m.normals[i] : Eigen::Vector3f::UnitZ();
      interleaved.insert(interleaved.end(), {m.positions[i].x(), m.positions[i].y(),
                                             m.positions[i].z(), n.x(), n.y(), n.z()});
    }
    GpuMesh g;
    g.count = static_cast<GLsizei>(m.indices.size());
    gl_.GenVertexArrays(1, &g.vao);
    gl_.GenBuffers(1, &g.vbo);
    gl_.GenBuffers(1, &g.ibo);
    gl_.BindVertexArray(g.vao);
    gl_.BindBuffer(GL_ARRAY_BUFFER, g.vbo);
    gl_.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(interleaved.size() * sizeof(float)),
                   interleaved.data(), GL_STATIC_DRAW);
    gl_.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ibo);
    gl_.BufferData(GL_ELEMENT_ARRAY_BUFFER,
                   static_cast<GLsizeiptr>(m.indices.size() * sizeof(std::uint32_t)),
                   m.indices.data(), GL_STATIC_DRAW);
    gl_.EnableVertexAttribArray(0);
    gl_.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
    gl_.EnableVertexAttribArray(1);
    gl_.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                            reinterpret_cast<const void*>(3 * sizeof(float)));
    gl_.BindVertexArray(0);
    return g;
  }

  void release(GpuMesh& g) {
    gl_.DeleteBuffers(1, &g.vbo);
    gl_.DeleteBuffers(1, &g.ibo);
    gl_.DeleteVertexArrays(1, &g.vao);
    g = GpuMesh{};
  }

  void release_framebuffer() {
    if (fbo_) gl_.DeleteFramebuffers(1, &fbo_);
    if (color_rb_) gl_.DeleteRenderbuffers(1, &color_rb_);
    if (depth_rb_) gl_.DeleteRenderbuffers(1, &depth_rb_);
    fbo_ = color_rb_ = depth_rb_ = 0;
  }

  // Draws `mesh` with model matrix M = X * diag(scale).
  void draw(const GpuMesh& mesh, const Eigen::Isometry3f& X, const Eigen::Vector3f& scale,
            const Color& c, int mode) {
    Eigen::Matrix4f M = Eigen::Matrix4f::Identity();
    M.topLeftCorner<3, 3>() = X.linear() * scale.asDiagonal();
    M.topRightCorner<3, 1>() = X.translation();
    // Normals transform with (R S)^-T = R S^-1.
    const Eigen::Matrix3f N = X.linear() * scale.cwiseInverse().asDiagonal();
    const Eigen::Matrix4f mvp = view_projection_ * M;
    const float color[4] = {c.r, c.g, c.b, c.a};
    gl_.UniformMatrix4fv(u_mvp_, 1, GL_FALSE, mvp.data());
    gl_.UniformMatrix4fv(u_model_, 1, GL_FALSE, M.data());
    gl_.UniformMatrix3fv(u_normal_, 1, GL_FALSE, N.data());
    gl_.Uniform4fv(u_color_, 1, color);
    gl_.Uniform1i(u_mode_, mode);
    gl_.BindVertexArray(mesh.vao);
    gl_.DrawElements(GL_TRIANGLES, mesh.count, GL_UNSIGNED_INT, nullptr);
  }

  const GpuMesh* mesh_for(const Shape& s) {
    if (!s.mesh) return nullptr;
    auto it = meshes_.find(s.mesh.get());
    if (it == meshes_.end())
      it = meshes_.emplace(s.mesh.get(), MeshEntry{s.mesh, upload(*s.mesh)}).first;
    return &it->second.gpu;
  }

  void draw_shape(const Shape& s) {
    const int mode = s.checker ? 2 : 0;
    switch (s.kind) {
      case ShapeKind::Box:
        draw(box_, s.X_world_shape, s.size, s.color, mode);
        break;
      case ShapeKind::Sphere:
        draw(sphere_, s.X_world_shape, s.size, s.color, mode);
        break;
      case ShapeKind::Cylinder:
        draw(cylinder_, s.X_world_shape, s.size, s.color, mode);
        break;
      case ShapeKind::Capsule: {
        const float r = s.size.x(), half = 0.5f * s.size.z();
        draw(cylinder_, s.X_world_shape, s.size, s.color, mode);
        for (float sign : {-1.0f, 1.0f}) {
          const Eigen::Isometry3f X = s.X_world_shape * Eigen::Translation3f(0, 0, sign * half);
          draw(sphere_, X, Eigen::Vector3f::Constant(r), s.color, mode);
        }
        break;
      }
      case ShapeKind::Mesh:
        if (const GpuMesh* g = mesh_for(s)) draw(*g, s.X_world_shape, s.size, s.color, mode);
        break;
    }
  }

  void draw_arrow(const Arrow& a) {
    const float length = a.vector.norm();
    if (!(length > 1e-6f)) return;
    const Eigen::Vector3f dir = a.vector / length;
    const float head = std::min(0.35f * length, 6.0f * a.radius);
    Eigen::Isometry3f X = Eigen::Isometry3f::Identity();
    X.linear() = Eigen::Quaternionf::FromTwoVectors(Eigen::Vector3f::UnitZ(), dir).matrix();
    const float shaft = length - head;
    X.translation() = a.origin + 0.5f * shaft * dir;
    draw(cylinder_, X, Eigen::Vector3f(a.radius, a.radius, shaft), a.color, 0);
    X.translation() = a.origin + shaft * dir;
    draw(cone_, X, Eigen::Vector3f(2.2f * a.radius, 2.2f * a.radius, head), a.color, 0);
  }

  void draw_line(const LineStrip& l) {
    if (l.points.size() < 2) return;
    const Eigen::Matrix4f I = Eigen::Matrix4f::Identity();
    const Eigen::Matrix3f N = Eigen::Matrix3f::Identity();
    const float color[4] = {l.color.r, l.color.g, l.color.b, l.color.a};
    gl_.UniformMatrix4fv(u_mvp_, 1, GL_FALSE, view_projection_.data());
    gl_.UniformMatrix4fv(u_model_, 1, GL_FALSE, I.data());
    gl_.UniformMatrix3fv(u_normal_, 1, GL_FALSE, N.data());
    gl_.Uniform4fv(u_color_, 1, color);
    gl_.Uniform1i(u_mode_, 1);
    gl_.LineWidth(l.width);
    gl_.BindVertexArray(line_vao_);
    gl_.BindBuffer(GL_ARRAY_BUFFER, line_vbo_);
    gl_.BufferData(GL_ARRAY_BUFFER,
                   static_cast<GLsizeiptr>(l.points.size() * sizeof(Eigen::Vector3f)),
                   l.points.data(), GL_STREAM_DRAW);
    gl_.VertexAttrib3f(1, 0.0f, 0.0f, 1.0f);
    gl_.DrawArrays(GL_LINE_STRIP, 0, static_cast<GLsizei>(l.points.size()));
  }

  void draw_footprint(const Footprint& f) {
    draw(square_, f.X_world_footprint, Eigen::Vector3f(f.size.x(), f.size.y(), 1.0f), f.color, 0);
  }

  std::unique_ptr<GlContext> context_;
  GlApi gl_;
  GLuint program_ = 0;
  GLint u_mvp_ = -1, u_model_ = -1, u_normal_ = -1, u_color_ = -1, u_mode_ = -1, u_light_ = -1;
  GpuMesh box_, cylinder_, sphere_, cone_, square_;
  GLuint line_vao_ = 0, line_vbo_ = 0;
  GLuint fbo_ = 0, color_rb_ = 0, depth_rb_ = 0;
  std::unordered_map<const MeshData*, MeshEntry> meshes_;
  Eigen::Matrix4f view_projection_ = Eigen::Matrix4f::Identity();
  Image image_;
};

}  // namespace

std::string_view backend_name(Backend b) {
  return b == Backend::OSMesa ? "osmesa" : "egl";
}

std::optional<Backend> parse_backend(std::string_view name) {
  if (name == "osmesa") return Backend::OSMesa;
  if (name == "egl") return Backend::Egl;
  return std::nullopt;
}

std::unique_ptr<Renderer> make_renderer(Backend backend, int width, int height) {
  auto context = backend == Backend::OSMesa ? make_osmesa_context() : make_egl_context();
  return std::make_unique<GlRenderer>(std::move(context), width, height);
}

}  // namespace corniche::render
