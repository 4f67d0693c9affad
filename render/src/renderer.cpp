#include "render/renderer.h"

#include <algorithm>
#include <cstring>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include "gl_api.h"

namespace render {

namespace {

const char* const kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_color;
layout(location = 3) in vec4 a_tint;
layout(location = 4) in float a_occlusion;
uniform mat4 u_view;
uniform mat4 u_projection;
out vec3 v_normal;
out vec3 v_position;
out vec3 v_color;
out vec4 v_tint;
out float v_occlusion;
void main() {
  v_occlusion = a_occlusion;
  v_color = a_color;
  v_tint = a_tint;
  vec4 p = u_view * vec4(a_position, 1.0);
  v_position = p.xyz;
  v_normal = mat3(u_view) * a_normal;
  gl_Position = u_projection * p;
}
)";

// Blinn-Phong with a key, a fill and a rim light in eye space; output gamma 2.2 (display).
// Vertex colours (an error view) are display colours, lit only by the key so that the shape
// reads: 60% of the colour facing away from it, all of it facing it; no gamma, no specular.
const char* const kFragmentShader = R"(#version 330 core
in vec3 v_normal;
in vec3 v_position;
in vec3 v_color;
in vec4 v_tint;                // the mesh's painted regions: factors of colour and opacity
in float v_occlusion;          // the baked ambient occlusion (1 open; 1 without one)
uniform int u_mode;            // 0 shaded, 1 wireframe, 2 vertex colours, 3 studio
uniform vec4 u_wire_color;
uniform vec3 u_color;
uniform float u_specular;
uniform float u_shininess;
uniform float u_opacity;       // 1 opaque; below 1 the part is alpha-blended
uniform vec3 u_light_dir[3];   // key, fill, rim (normalised, towards the light)
uniform vec3 u_light_color[3];
uniform float u_ambient;
uniform float u_rim_power;
uniform int u_perspective;
uniform float u_occlusion;     // studio: how much of the occlusion darkens the light
uniform vec3 u_sky;            // studio: the ambient from above and from below
uniform vec3 u_ground;
out vec4 o_color;
void main() {
  if (u_mode == 1) {
    o_color = u_wire_color;
    return;
  }
  float len = length(v_normal);
  vec3 n = len > 1e-20 ? v_normal / len : vec3(0.0, 0.0, 1.0);
  if (!gl_FrontFacing) n = -n;
  if (u_mode == 2) {
    o_color = vec4(clamp(v_color * (0.6 + 0.4 * max(dot(n, u_light_dir[0]), 0.0)), 0.0, 1.0),
                   u_opacity * v_tint.a);
    return;
  }
  vec3 v = u_perspective == 1 ? normalize(-v_position) : vec3(0.0, 0.0, 1.0);
  vec3 base = u_color * v_tint.rgb;
  if (u_mode == 3) {
    // Studio: a sky-and-ground ambient and every light darkened by the occlusion; the ambient
    // takes all of it, the lights a little less (they come from one side).
    float ao = mix(1.0, clamp(v_occlusion, 0.0, 1.0), u_occlusion);
    vec3 c = ao * ao * mix(u_ground, u_sky, clamp(0.5 + 0.5 * n.y, 0.0, 1.0)) * base;
    float lit = mix(1.0, ao, 0.85);
    for (int i = 0; i < 2; ++i) {
      vec3 l = u_light_dir[i];
      float d = max(dot(n, l), 0.0);
      vec3 h = normalize(l + v);
      float s = d > 0.0 ? u_specular * pow(max(dot(n, h), 0.0), u_shininess) : 0.0;
      c += u_light_color[i] * lit * (base * d + vec3(s * ao));
    }
    float facing = max(dot(n, v), 0.0);
    float rim = pow(1.0 - facing, u_rim_power) * clamp(0.5 + 0.5 * dot(n, u_light_dir[2]), 0.0, 1.0);
    c += u_light_color[2] * rim * ao * mix(base, vec3(1.0), 0.5);
    o_color = vec4(pow(clamp(c, 0.0, 1.0), vec3(1.0 / 2.2)), u_opacity * v_tint.a);
    return;
  }
  vec3 c = u_ambient * base;
  for (int i = 0; i < 2; ++i) {
    vec3 l = u_light_dir[i];
    float d = max(dot(n, l), 0.0);
    vec3 h = normalize(l + v);
    float s = d > 0.0 ? u_specular * pow(max(dot(n, h), 0.0), u_shininess) : 0.0;
    c += u_light_color[i] * (base * d + vec3(s));
  }
  float facing = max(dot(n, v), 0.0);
  float rim = pow(1.0 - facing, u_rim_power) * clamp(0.5 + 0.5 * dot(n, u_light_dir[2]), 0.0, 1.0);
  c += u_light_color[2] * rim * mix(base, vec3(1.0), 0.5);
  o_color = vec4(pow(clamp(c, 0.0, 1.0), vec3(1.0 / 2.2)), u_opacity * v_tint.a);
}
)";

}  // namespace

struct Renderer::Impl {
  const GlContext& context;
  GlApi gl;
  int width = 0;
  int height = 0;
  int samples = 1;
  GLuint program = 0, vao = 0, vbo_position = 0, vbo_normal = 0, vbo_color = 0, vbo_tint = 0,
         vbo_occlusion = 0, ibo = 0;
  GLuint fbo_msaa = 0, rb_color_msaa = 0, rb_depth_msaa = 0, fbo_resolve = 0, rb_resolve = 0;
  GLint u_view = -1, u_projection = -1, u_mode = -1, u_wire_color = -1, u_color = -1,
        u_specular = -1, u_shininess = -1, u_opacity = -1, u_light_dir = -1, u_light_color = -1,
        u_ambient = -1, u_rim_power = -1, u_perspective = -1, u_occlusion = -1, u_sky = -1,
        u_ground = -1;
  // Topology: triangles grouped by material, one draw range per material.
  bool has_topology = false;
  bool has_tint = false;     // the topology's mesh has painted regions (attribute 3 is an array)
  size_t num_occlusion = 0;  // set_occlusion's values (attribute 4 is an array); 0: none
  size_t num_vertices = 0, num_faces = 0;
  struct Range {
    uint16_t material;
    GLsizei first;  // in indices
    GLsizei count;
    bool painted_alpha;  // a vertex tint alpha below 1 on one of its triangles: blended
  };
  std::vector<Range> ranges;
  std::vector<uint8_t> row_buffer;

  explicit Impl(const GlContext& c) : context(c), gl(c) {}

  GLuint compile(GLenum stage, const char* source, const char* name) {
    GLuint shader = gl.CreateShader(stage);
    if (!shader)
      throw std::runtime_error(std::string("offscreen GL: glCreateShader failed for ") + name);
    gl.ShaderSource(shader, 1, &source, nullptr);
    gl.CompileShader(shader);
    GLint ok = 0;
    gl.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      char log[4096] = {0};
      gl.GetShaderInfoLog(shader, sizeof log, nullptr, log);
      gl.DeleteShader(shader);
      throw std::runtime_error(std::string("offscreen GL: the ") + name +
                               " shader did not compile: " + log);
    }
    return shader;
  }

  void build_program() {
    GLuint vs = compile(GL_VERTEX_SHADER, kVertexShader, "vertex");
    GLuint fs = 0;
    try {
      fs = compile(GL_FRAGMENT_SHADER, kFragmentShader, "fragment");
    } catch (...) {
      gl.DeleteShader(vs);
      throw;
    }
    program = gl.CreateProgram();
    gl.AttachShader(program, vs);
    gl.AttachShader(program, fs);
    gl.LinkProgram(program);
    gl.DeleteShader(vs);
    gl.DeleteShader(fs);
    GLint ok = 0;
    gl.GetProgramiv(program, GL_LINK_STATUS, &ok);
    if (!ok) {
      char log[4096] = {0};
      gl.GetProgramInfoLog(program, sizeof log, nullptr, log);
      throw std::runtime_error(std::string("offscreen GL: the shader program did not link: ") +
                               log);
    }
    u_view = gl.GetUniformLocation(program, "u_view");
    u_projection = gl.GetUniformLocation(program, "u_projection");
    u_mode = gl.GetUniformLocation(program, "u_mode");
    u_wire_color = gl.GetUniformLocation(program, "u_wire_color");
    u_color = gl.GetUniformLocation(program, "u_color");
    u_specular = gl.GetUniformLocation(program, "u_specular");
    u_shininess = gl.GetUniformLocation(program, "u_shininess");
    u_opacity = gl.GetUniformLocation(program, "u_opacity");
    u_light_dir = gl.GetUniformLocation(program, "u_light_dir");
    u_light_color = gl.GetUniformLocation(program, "u_light_color");
    u_ambient = gl.GetUniformLocation(program, "u_ambient");
    u_rim_power = gl.GetUniformLocation(program, "u_rim_power");
    u_perspective = gl.GetUniformLocation(program, "u_perspective");
    u_occlusion = gl.GetUniformLocation(program, "u_occlusion");
    u_sky = gl.GetUniformLocation(program, "u_sky");
    u_ground = gl.GetUniformLocation(program, "u_ground");
    gl.check("linking the shader program");
  }

  void build_framebuffers() {
    GLint max_samples = 1;
    gl.GetIntegerv(GL_MAX_SAMPLES, &max_samples);
    samples = std::max(1, std::min(samples, static_cast<int>(max_samples)));
    gl.GenFramebuffers(1, &fbo_msaa);
    gl.GenRenderbuffers(1, &rb_color_msaa);
    gl.GenRenderbuffers(1, &rb_depth_msaa);
    gl.BindFramebuffer(GL_FRAMEBUFFER, fbo_msaa);
    gl.BindRenderbuffer(GL_RENDERBUFFER, rb_color_msaa);
    gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, width, height);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                               rb_color_msaa);
    gl.BindRenderbuffer(GL_RENDERBUFFER, rb_depth_msaa);
    gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, width,
                                      height);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, rb_depth_msaa);
    gl.check("creating the multisampled framebuffer");
    if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      throw std::runtime_error("offscreen GL: the multisampled framebuffer (" +
                               std::to_string(width) + "x" + std::to_string(height) + ", " +
                               std::to_string(samples) + " samples) is incomplete");
    }
    gl.GenFramebuffers(1, &fbo_resolve);
    gl.GenRenderbuffers(1, &rb_resolve);
    gl.BindFramebuffer(GL_FRAMEBUFFER, fbo_resolve);
    gl.BindRenderbuffer(GL_RENDERBUFFER, rb_resolve);
    gl.RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb_resolve);
    gl.check("creating the resolve framebuffer");
    if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      throw std::runtime_error("offscreen GL: the resolve framebuffer is incomplete");
    }
  }

  void build_vertex_arrays() {
    gl.GenVertexArrays(1, &vao);
    gl.BindVertexArray(vao);
    gl.GenBuffers(1, &vbo_position);
    gl.GenBuffers(1, &vbo_normal);
    gl.GenBuffers(1, &vbo_color);
    gl.GenBuffers(1, &vbo_tint);
    gl.GenBuffers(1, &vbo_occlusion);
    gl.GenBuffers(1, &ibo);
    gl.BindBuffer(GL_ARRAY_BUFFER, vbo_position);
    gl.EnableVertexAttribArray(0);
    gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
    gl.BindBuffer(GL_ARRAY_BUFFER, vbo_normal);
    gl.EnableVertexAttribArray(1);
    gl.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
    gl.BindBuffer(GL_ARRAY_BUFFER, vbo_color);
    gl.EnableVertexAttribArray(2);
    gl.VertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
    gl.BindBuffer(GL_ARRAY_BUFFER, vbo_tint);
    gl.VertexAttribPointer(3, 4, GL_FLOAT, GL_FALSE, 4 * sizeof(float), nullptr);
    gl.DisableVertexAttribArray(3);
    gl.VertexAttrib4f(3, 1.0f, 1.0f, 1.0f, 1.0f);  // no painted regions
    gl.BindBuffer(GL_ARRAY_BUFFER, vbo_occlusion);
    gl.VertexAttribPointer(4, 1, GL_FLOAT, GL_FALSE, sizeof(float), nullptr);
    gl.DisableVertexAttribArray(4);
    gl.VertexAttrib1f(4, 1.0f);  // no occlusion
    gl.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo);
    gl.check("creating the vertex arrays");
  }

  void release() {
    if (program) gl.DeleteProgram(program);
    if (vao) gl.DeleteVertexArrays(1, &vao);
    GLuint buffers[] = {vbo_position, vbo_normal, vbo_color, vbo_tint, vbo_occlusion, ibo};
    gl.DeleteBuffers(6, buffers);
    GLuint fbos[] = {fbo_msaa, fbo_resolve};
    gl.DeleteFramebuffers(2, fbos);
    GLuint rbs[] = {rb_color_msaa, rb_depth_msaa, rb_resolve};
    gl.DeleteRenderbuffers(3, rbs);
  }
};

Renderer::Renderer(const GlContext& context, const RendererOptions& options)
    : impl_(std::make_unique<Impl>(context)) {
  if (options.width < 1 || options.height < 1 || options.width > 16384 || options.height > 16384) {
    throw std::invalid_argument("Renderer: size " + std::to_string(options.width) + "x" +
                                std::to_string(options.height) + " is outside 1..16384");
  }
  Impl& r = *impl_;
  context.ensure_current();
  r.width = options.width;
  r.height = options.height;
  r.samples = options.samples;
  try {
    r.gl.GetError();  // clear anything left by context creation
    r.build_program();
    r.build_framebuffers();
    r.build_vertex_arrays();
  } catch (...) {
    r.release();
    throw;
  }
}

Renderer::~Renderer() {
  try {
    impl_->context.ensure_current();
    impl_->release();
  } catch (...) {
    // The context is gone or cannot be made current: its objects went with it.
  }
}

int Renderer::width() const { return impl_->width; }
int Renderer::height() const { return impl_->height; }
int Renderer::samples() const { return impl_->samples; }

void Renderer::set_topology(const rig::Mesh& mesh) {
  Impl& r = *impl_;
  r.context.ensure_current();
  const auto& tm = mesh.trimesh;
  const size_t nf = tm.n_faces();
  const size_t nv = tm.n_vertices();
  if (!mesh.face_material.empty() && mesh.face_material.size() != nf) {
    throw std::invalid_argument("Renderer: face_material has " +
                                std::to_string(mesh.face_material.size()) + " entries for " +
                                std::to_string(nf) + " faces");
  }
  if (!mesh.vertex_tint.empty() && mesh.vertex_tint.size() != nv) {
    throw std::invalid_argument("Renderer: vertex_tint has " +
                                std::to_string(mesh.vertex_tint.size()) + " entries for " +
                                std::to_string(nv) + " vertices");
  }
  const size_t num_materials = std::max<size_t>(1, mesh.materials.size());
  // Counting sort of the faces by material: one contiguous index range per material.
  std::vector<size_t> count(num_materials + 1, 0);
  auto material_of = [&](size_t f) -> size_t {
    const size_t m = mesh.face_material.empty() ? 0 : mesh.face_material[f];
    return m < num_materials ? m : 0;
  };
  for (size_t f = 0; f < nf; ++f) ++count[material_of(f) + 1];
  std::partial_sum(count.begin(), count.end(), count.begin());
  std::vector<uint32_t> indices(nf * 3);
  std::vector<size_t> cursor(count.begin(), count.end() - 1);
  for (const auto fh : tm.faces()) {
    const size_t f = static_cast<size_t>(fh.idx());
    size_t slot = cursor[material_of(f)]++;
    int k = 0;
    for (const auto vh : tm.fv_range(fh)) {
      if (k < 3) indices[slot * 3 + k] = static_cast<uint32_t>(vh.idx());
      ++k;
    }
    if (k != 3)
      throw std::invalid_argument("Renderer: face " + std::to_string(f) + " is not a triangle");
  }
  r.ranges.clear();
  for (size_t m = 0; m < num_materials; ++m) {
    if (count[m + 1] > count[m]) {
      bool painted_alpha = false;
      for (size_t i = count[m] * 3; i < count[m + 1] * 3 && !mesh.vertex_tint.empty(); ++i)
        painted_alpha = painted_alpha || mesh.vertex_tint[indices[i]][3] < 1.0f;
      r.ranges.push_back({static_cast<uint16_t>(m), static_cast<GLsizei>(count[m] * 3),
                          static_cast<GLsizei>((count[m + 1] - count[m]) * 3), painted_alpha});
    }
  }
  r.gl.BindVertexArray(r.vao);
  r.gl.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, r.ibo);
  r.gl.BufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * 4),
                  indices.data(), GL_STATIC_DRAW);
  const auto bytes = static_cast<GLsizeiptr>(nv * 3 * sizeof(float));
  r.gl.BindBuffer(GL_ARRAY_BUFFER, r.vbo_position);
  r.gl.BufferData(GL_ARRAY_BUFFER, bytes, nullptr, GL_DYNAMIC_DRAW);
  r.gl.BindBuffer(GL_ARRAY_BUFFER, r.vbo_normal);
  r.gl.BufferData(GL_ARRAY_BUFFER, bytes, nullptr, GL_DYNAMIC_DRAW);
  r.gl.BindBuffer(GL_ARRAY_BUFFER, r.vbo_color);
  r.gl.BufferData(GL_ARRAY_BUFFER, bytes, nullptr, GL_DYNAMIC_DRAW);
  // The painted regions belong to the topology (they move with their vertices).
  if (mesh.vertex_tint.empty()) {
    r.gl.DisableVertexAttribArray(3);
    r.gl.VertexAttrib4f(3, 1.0f, 1.0f, 1.0f, 1.0f);
  } else {
    r.gl.BindBuffer(GL_ARRAY_BUFFER, r.vbo_tint);
    r.gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(nv * 4 * sizeof(float)),
                    mesh.vertex_tint.front().data(), GL_STATIC_DRAW);
    r.gl.EnableVertexAttribArray(3);
  }
  r.has_tint = !mesh.vertex_tint.empty();
  r.gl.check("uploading the mesh topology");
  r.num_vertices = nv;
  r.num_faces = nf;
  r.has_topology = true;
}

void Renderer::set_occlusion(const std::vector<float>& occlusion) {
  Impl& r = *impl_;
  r.context.ensure_current();
  r.gl.BindVertexArray(r.vao);
  if (occlusion.empty()) {
    r.gl.DisableVertexAttribArray(4);
  } else {
    r.gl.BindBuffer(GL_ARRAY_BUFFER, r.vbo_occlusion);
    r.gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(occlusion.size() * sizeof(float)),
                    occlusion.data(), GL_STATIC_DRAW);
    r.gl.EnableVertexAttribArray(4);
  }
  r.gl.check("uploading the occlusion");
  r.num_occlusion = occlusion.size();
}

void Renderer::draw(const rig::Mesh& mesh, const Camera& camera, const Look& look,
                    const std::vector<Color>* vertex_colors) {
  Impl& r = *impl_;
  r.context.ensure_current();
  if (!r.has_topology) set_topology(mesh);
  const auto& tm = mesh.trimesh;
  if (tm.n_vertices() != r.num_vertices || tm.n_faces() != r.num_faces) {
    throw std::invalid_argument("Renderer: the mesh has " + std::to_string(tm.n_vertices()) +
                                " vertices and " + std::to_string(tm.n_faces()) +
                                " faces; the uploaded topology has " +
                                std::to_string(r.num_vertices) + " and " +
                                std::to_string(r.num_faces) + " (call set_topology)");
  }
  if (!tm.has_vertex_normals())
    throw std::invalid_argument("Renderer: the mesh has no vertex normals");
  if (r.num_occlusion != 0 && r.num_occlusion != r.num_vertices) {
    throw std::invalid_argument("Renderer: " + std::to_string(r.num_occlusion) +
                                " occlusion values for " + std::to_string(r.num_vertices) +
                                " vertices");
  }
  if (vertex_colors && vertex_colors->size() != r.num_vertices) {
    throw std::invalid_argument("Renderer: " + std::to_string(vertex_colors->size()) +
                                " vertex colours for " + std::to_string(r.num_vertices) +
                                " vertices");
  }
  GlApi& gl = r.gl;
  const auto bytes = static_cast<GLsizeiptr>(r.num_vertices * 3 * sizeof(float));
  gl.BindVertexArray(r.vao);
  if (r.num_vertices > 0) {
    gl.BindBuffer(GL_ARRAY_BUFFER, r.vbo_position);
    gl.BufferSubData(GL_ARRAY_BUFFER, 0, bytes, tm.points()[0].data());
    gl.BindBuffer(GL_ARRAY_BUFFER, r.vbo_normal);
    gl.BufferSubData(GL_ARRAY_BUFFER, 0, bytes, tm.vertex_normals()[0].data());
    if (vertex_colors) {
      gl.BindBuffer(GL_ARRAY_BUFFER, r.vbo_color);
      gl.BufferSubData(GL_ARRAY_BUFFER, 0, bytes, vertex_colors->front().data());
    }
  }

  gl.BindFramebuffer(GL_FRAMEBUFFER, r.fbo_msaa);
  gl.Viewport(0, 0, r.width, r.height);
  gl.ClearColor(look.background[0], look.background[1], look.background[2], 1.0f);
  gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  gl.Enable(GL_DEPTH_TEST);
  gl.DepthFunc(GL_LESS);
  gl.DepthMask(GL_TRUE);
  gl.Disable(GL_BLEND);
  gl.Enable(GL_MULTISAMPLE);

  gl.UseProgram(r.program);
  // A constant attribute is context state, not the vertex array's: set it for each draw.
  if (!r.has_tint) gl.VertexAttrib4f(3, 1.0f, 1.0f, 1.0f, 1.0f);
  if (r.num_occlusion == 0) gl.VertexAttrib1f(4, 1.0f);
  gl.UniformMatrix4fv(r.u_view, 1, GL_FALSE, camera.view.data());
  gl.UniformMatrix4fv(r.u_projection, 1, GL_FALSE, camera.projection.data());
  gl.Uniform1i(r.u_perspective, camera.perspective ? 1 : 0);
  float dirs[9], colors[9];
  const Light* lights[3] = {&look.key, &look.fill, &look.rim};
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3f d = lights[i]->direction;
    d = d.norm() > 0.0f ? d.normalized() : Eigen::Vector3f(0.0f, 0.0f, 1.0f);
    for (int k = 0; k < 3; ++k) {
      dirs[i * 3 + k] = d[k];
      colors[i * 3 + k] = lights[i]->color[k];
    }
  }
  gl.Uniform3fv(r.u_light_dir, 3, dirs);
  gl.Uniform3fv(r.u_light_color, 3, colors);
  gl.Uniform1f(r.u_ambient, look.ambient);
  gl.Uniform1f(r.u_rim_power, look.rim_power);
  gl.Uniform1i(r.u_mode, vertex_colors ? 2 : look.studio ? 3 : 0);
  if (look.studio) {
    gl.Uniform1f(r.u_occlusion, std::clamp(look.occlusion, 0.0f, 1.0f));
    gl.Uniform3fv(r.u_sky, 1, look.sky.data());
    gl.Uniform3fv(r.u_ground, 1, look.ground.data());
  }

  const rig::Material fallback;
  if (look.wireframe) {
    gl.Enable(GL_POLYGON_OFFSET_FILL);
    gl.PolygonOffset(1.0f, 1.0f);
  }
  gl.PolygonMode(GL_FRONT_AND_BACK, GL_FILL);
  auto material_of = [&](const Impl::Range& range) -> const rig::Material& {
    return range.material < mesh.materials.size() ? mesh.materials[range.material] : fallback;
  };
  auto draw_range = [&](const Impl::Range& range) {
    gl.DrawElements(GL_TRIANGLES, range.count, GL_UNSIGNED_INT,
                    reinterpret_cast<const void*>(static_cast<uintptr_t>(range.first) * 4));
  };
  // Opaque parts first, then the alpha-blended ones in material order (depth tested against the
  // opaque parts, not written, so blended parts never hide each other); hidden parts not at all.
  for (const bool blended : {false, true}) {
    if (blended) {
      gl.Enable(GL_BLEND);
      // Colour blends; destination alpha stays 1 (the image is opaque).
      gl.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
      gl.DepthMask(GL_FALSE);
    }
    for (const auto& range : r.ranges) {
      const rig::Material& m = material_of(range);
      const float opacity = std::clamp(m.opacity, 0.0f, 1.0f);
      if (!m.visible || opacity <= 0.0f || (opacity < 1.0f || range.painted_alpha) != blended)
        continue;
      gl.Uniform3fv(r.u_color, 1, m.color.data());
      gl.Uniform1f(r.u_specular, m.specular);
      gl.Uniform1f(r.u_shininess, std::max(1.0f, m.shininess));
      gl.Uniform1f(r.u_opacity, opacity);
      draw_range(range);
    }
  }
  gl.DepthMask(GL_TRUE);
  gl.Disable(GL_BLEND);
  if (look.wireframe) {
    gl.Disable(GL_POLYGON_OFFSET_FILL);
    gl.Enable(GL_BLEND);
    // Colour blends; destination alpha stays 1 (the image is opaque).
    gl.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
    gl.DepthMask(GL_FALSE);
    gl.DepthFunc(GL_LEQUAL);
    gl.PolygonMode(GL_FRONT_AND_BACK, GL_LINE);
    const float wire[4] = {look.wire_color[0], look.wire_color[1], look.wire_color[2],
                           look.wire_opacity};
    gl.Uniform1i(r.u_mode, 1);
    gl.Uniform4fv(r.u_wire_color, 1, wire);
    for (const auto& range : r.ranges) {
      const rig::Material& m = material_of(range);
      if (m.visible && m.opacity > 0.0f) draw_range(range);
    }
    gl.PolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    gl.DepthMask(GL_TRUE);
    gl.Disable(GL_BLEND);
  }
  gl.check("drawing the mesh");

  gl.BindFramebuffer(GL_READ_FRAMEBUFFER, r.fbo_msaa);
  gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, r.fbo_resolve);
  gl.BlitFramebuffer(0, 0, r.width, r.height, 0, 0, r.width, r.height, GL_COLOR_BUFFER_BIT,
                     GL_NEAREST);
  gl.check("resolving the multisampled image (glBlitFramebuffer)");
}

void Renderer::read(Image& out) {
  Impl& r = *impl_;
  r.context.ensure_current();
  GlApi& gl = r.gl;
  out.resize(r.width, r.height);
  gl.BindFramebuffer(GL_READ_FRAMEBUFFER, r.fbo_resolve);
  gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
  gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl.ReadPixels(0, 0, r.width, r.height, GL_RGBA, GL_UNSIGNED_BYTE, out.pixels.data());
  gl.check("reading the image back (glReadPixels)");
  // GL's rows run bottom to top.
  const size_t stride = static_cast<size_t>(r.width) * 4;
  r.row_buffer.resize(stride);
  for (int y = 0; y < r.height / 2; ++y) {
    uint8_t* a = out.pixels.data() + y * stride;
    uint8_t* b = out.pixels.data() + (r.height - 1 - y) * stride;
    std::memcpy(r.row_buffer.data(), a, stride);
    std::memcpy(a, b, stride);
    std::memcpy(b, r.row_buffer.data(), stride);
  }
}

Image Renderer::render(const rig::Mesh& mesh, const Camera& camera, const Look& look,
                       const std::vector<Color>* vertex_colors) {
  draw(mesh, camera, look, vertex_colors);
  Image image;
  read(image);
  return image;
}

}  // namespace render
