#include "engine/render/renderer.hpp"

#include <algorithm>
#include <cstddef>
#include <vector>

#include "engine/render/gl.hpp"

namespace falconry::engine {

namespace {

constexpr const char* kSceneVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
uniform mat4 u_model;
uniform mat4 u_normal_matrix;
uniform mat4 u_view_projection;
uniform mat4 u_light_matrix;
out vec3 v_world;
out vec3 v_normal;
out vec4 v_light;
void main() {
  vec4 world = u_model * vec4(a_position, 1.0);
  v_world = world.xyz;
  v_normal = mat3(u_normal_matrix) * a_normal;
  v_light = u_light_matrix * world;
  gl_Position = u_view_projection * world;
}
)";

constexpr const char* kSceneFragment = R"(#version 330 core
in vec3 v_world;
in vec3 v_normal;
in vec4 v_light;
uniform vec4 u_colour;
uniform vec3 u_light_direction;
uniform vec3 u_eye;
uniform sampler2D u_shadow_map;
out vec4 out_colour;

float lit_fraction(float n_dot_l) {
  vec3 p = v_light.xyz / v_light.w * 0.5 + 0.5;
  if (p.z > 1.0 || p.x < 0.0 || p.x > 1.0 || p.y < 0.0 || p.y > 1.0) return 1.0;
  float bias = max(0.004 * (1.0 - n_dot_l), 0.0008);
  vec2 texel = 1.0 / vec2(textureSize(u_shadow_map, 0));
  float lit = 0.0;
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      lit += (p.z - bias > texture(u_shadow_map, p.xy + vec2(x, y) * texel).r) ? 0.0 : 1.0;
  return lit / 9.0;
}

void main() {
  vec3 n = normalize(v_normal);
  if (!gl_FrontFacing) n = -n;
  vec3 l = normalize(u_light_direction);
  vec3 v = normalize(u_eye - v_world);
  float n_dot_l = max(dot(n, l), 0.0);
  float lit = n_dot_l > 0.0 ? lit_fraction(n_dot_l) : 0.0;
  float ambient = 0.28 + 0.12 * n.z;  // a little sky from above
  float specular = pow(max(dot(n, normalize(l + v)), 0.0), 48.0) * 0.35 * lit;
  vec3 c = u_colour.rgb * (ambient + 0.75 * n_dot_l * lit) + vec3(specular);
  out_colour = vec4(pow(clamp(c, 0.0, 1.0), vec3(1.0 / 2.2)), u_colour.a);
}
)";

constexpr const char* kDepthVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
uniform mat4 u_light_model;
void main() { gl_Position = u_light_model * vec4(a_position, 1.0); }
)";

constexpr const char* kDepthFragment = R"(#version 330 core
void main() {}
)";

constexpr int kShadowMapSize = 2048;

struct GpuMesh {
  GLuint vao = 0, vbo = 0, ebo = 0;
  GLsizei index_count = 0;
  std::size_t vertex_count = 0;
};

bool compile(GLenum kind, const char* source, GLuint& shader, std::string& error) {
  shader = glCreateShader(kind);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok) return true;
  char log[1024] = {};
  glGetShaderInfoLog(shader, sizeof log, nullptr, log);
  error = std::string("a shader did not compile: ") + log;
  return false;
}

bool link(const char* vertex, const char* fragment, GLuint& program, std::string& error) {
  GLuint vs = 0, fs = 0;
  if (!compile(GL_VERTEX_SHADER, vertex, vs, error) || !compile(GL_FRAGMENT_SHADER, fragment, fs, error)) return false;
  program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (ok) return true;
  char log[1024] = {};
  glGetProgramInfoLog(program, sizeof log, nullptr, log);
  error = std::string("the shaders did not link: ") + log;
  return false;
}

}  // namespace

RenderView render_view(const Mat4f& view, int width, int height, float fovy, float near_m, float far_m) {
  RenderView v;
  v.view = view;
  v.projection = perspective(fovy, static_cast<float>(width) / static_cast<float>(std::max(1, height)), near_m, far_m);
  v.eye = view.block<3, 3>(0, 0).transpose() * -view.block<3, 1>(0, 3);
  return v;
}

struct Renderer::Impl {
  GLuint scene = 0, depth = 0;
  GLint u_model = -1, u_normal_matrix = -1, u_view_projection = -1, u_light_matrix = -1, u_colour = -1,
        u_light_direction = -1, u_eye = -1, u_shadow_map = -1, u_light_model = -1;
  GLuint shadow_fbo = 0, shadow_texture = 0;
  std::vector<GpuMesh> meshes;
  std::vector<MeshId> surfaces;  // a frame's n-th surface: its mesh

  ~Impl() {
    for (GpuMesh& m : meshes) {
      glDeleteBuffers(1, &m.vbo);
      glDeleteBuffers(1, &m.ebo);
      glDeleteVertexArrays(1, &m.vao);
    }
    if (shadow_fbo) glDeleteFramebuffers(1, &shadow_fbo);
    if (shadow_texture) glDeleteTextures(1, &shadow_texture);
    if (scene) glDeleteProgram(scene);
    if (depth) glDeleteProgram(depth);
  }

  enum class Pass { kShadow, kOpaque, kTranslucent };

  void draw_items(const DrawList& list, Pass pass, const Mat4f& view_projection, const Mat4f& light) {
    const bool shadow_pass = pass == Pass::kShadow;
    for (const DrawItem& item : list.items) {
      MeshId id = item.mesh;
      if (id >= kSurfaceMeshBase) id = id - kSurfaceMeshBase < surfaces.size() ? surfaces[id - kSurfaceMeshBase] : ~0u;
      if (id >= meshes.size()) continue;
      const bool translucent = item.colour.w() < 1.0f;
      if (shadow_pass && (!item.casts_shadow || translucent)) continue;
      if (pass == Pass::kOpaque && translucent) continue;
      if (pass == Pass::kTranslucent && !translucent) continue;
      const GpuMesh& m = meshes[id];
      if (shadow_pass) {
        const Mat4f lm = light * item.model;
        glUniformMatrix4fv(u_light_model, 1, GL_FALSE, lm.data());
      } else {
        Mat4f normal = Mat4f::Identity();
        normal.block<3, 3>(0, 0) = item.model.block<3, 3>(0, 0).inverse().transpose();
        glUniformMatrix4fv(u_model, 1, GL_FALSE, item.model.data());
        glUniformMatrix4fv(u_normal_matrix, 1, GL_FALSE, normal.data());
        glUniformMatrix4fv(u_view_projection, 1, GL_FALSE, view_projection.data());
        glUniform4fv(u_colour, 1, item.colour.data());
      }
      glBindVertexArray(m.vao);
      glDrawElements(GL_TRIANGLES, m.index_count, GL_UNSIGNED_INT, nullptr);
    }
  }
};

Renderer::Renderer() : impl_(std::make_unique<Impl>()) {}
Renderer::~Renderer() = default;

int Renderer::shadow_map_size() const { return kShadowMapSize; }

bool Renderer::init(std::string& error) {
  Impl& r = *impl_;
  if (!link(kSceneVertex, kSceneFragment, r.scene, error) || !link(kDepthVertex, kDepthFragment, r.depth, error))
    return false;
  r.u_model = glGetUniformLocation(r.scene, "u_model");
  r.u_normal_matrix = glGetUniformLocation(r.scene, "u_normal_matrix");
  r.u_view_projection = glGetUniformLocation(r.scene, "u_view_projection");
  r.u_light_matrix = glGetUniformLocation(r.scene, "u_light_matrix");
  r.u_colour = glGetUniformLocation(r.scene, "u_colour");
  r.u_light_direction = glGetUniformLocation(r.scene, "u_light_direction");
  r.u_eye = glGetUniformLocation(r.scene, "u_eye");
  r.u_shadow_map = glGetUniformLocation(r.scene, "u_shadow_map");
  r.u_light_model = glGetUniformLocation(r.depth, "u_light_model");

  glGenTextures(1, &r.shadow_texture);
  glBindTexture(GL_TEXTURE_2D, r.shadow_texture);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, kShadowMapSize, kShadowMapSize, 0, GL_DEPTH_COMPONENT,
               GL_FLOAT, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glGenFramebuffers(1, &r.shadow_fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, r.shadow_fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, r.shadow_texture, 0);
  glDrawBuffer(GL_NONE);
  glReadBuffer(GL_NONE);
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    error = "the shadow map framebuffer is incomplete (status " + std::to_string(status) + ")";
    return false;
  }
  // the primitives, in Primitive's order
  for (const Mesh& m : {box_mesh(), sphere_mesh(), cylinder_mesh(), cone_mesh(), plane_mesh()}) add_mesh(m);
  return true;
}

MeshId Renderer::add_mesh(const Mesh& mesh, bool dynamic) {
  GpuMesh m;
  glGenVertexArrays(1, &m.vao);
  glBindVertexArray(m.vao);
  glGenBuffers(1, &m.vbo);
  glBindBuffer(GL_ARRAY_BUFFER, m.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.vertices.size() * sizeof(MeshVertex)),
               mesh.vertices.data(), dynamic ? GL_DYNAMIC_DRAW : GL_STATIC_DRAW);
  glGenBuffers(1, &m.ebo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, m.ebo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(std::uint32_t)),
               mesh.indices.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(MeshVertex),
                        reinterpret_cast<const void*>(offsetof(MeshVertex, position)));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(MeshVertex),
                        reinterpret_cast<const void*>(offsetof(MeshVertex, normal)));
  glBindVertexArray(0);
  m.index_count = static_cast<GLsizei>(mesh.indices.size());
  m.vertex_count = mesh.vertices.size();
  impl_->meshes.push_back(m);
  return static_cast<MeshId>(impl_->meshes.size() - 1);
}

void Renderer::update_mesh(MeshId id, const Mesh& mesh) {
  if (id >= impl_->meshes.size()) return;
  const GpuMesh& m = impl_->meshes[id];
  if (mesh.vertices.size() != m.vertex_count) return;  // not the same topology
  glBindBuffer(GL_ARRAY_BUFFER, m.vbo);
  glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(mesh.vertices.size() * sizeof(MeshVertex)),
                  mesh.vertices.data());
}

void Renderer::render(const DrawList& list, const RenderView& view, int width, int height) {
  Impl& r = *impl_;
  // the frame's surfaces: a buffer per slot, made once, its vertices replaced
  // each frame (and the whole buffer when the slot's topology changes)
  for (std::size_t i = 0; i < list.surfaces.size(); ++i) {
    const Mesh& mesh = *list.surfaces[i];
    if (i == r.surfaces.size()) {
      r.surfaces.push_back(add_mesh(mesh, true));
      continue;
    }
    GpuMesh& m = r.meshes[r.surfaces[i]];
    if (mesh.vertices.size() == m.vertex_count && static_cast<GLsizei>(mesh.indices.size()) == m.index_count) {
      update_mesh(r.surfaces[i], mesh);
      continue;
    }
    glBindBuffer(GL_ARRAY_BUFFER, m.vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.vertices.size() * sizeof(MeshVertex)),
                 mesh.vertices.data(), GL_DYNAMIC_DRAW);
    glBindVertexArray(m.vao);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, m.ebo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(std::uint32_t)),
                 mesh.indices.data(), GL_STATIC_DRAW);
    glBindVertexArray(0);
    m.vertex_count = mesh.vertices.size();
    m.index_count = static_cast<GLsizei>(mesh.indices.size());
  }
  // the light's frustum: an orthographic box around the bounds, seen from the light
  const Vec3f l = list.light_direction.normalized();
  const float radius = std::max(list.bounds_radius_m, 0.01f);
  const Mat4f light_view = look_at(list.bounds_centre + 2.0f * radius * l, list.bounds_centre,
                                   std::abs(l.z()) > 0.99f ? Vec3f::UnitY() : Vec3f::UnitZ());
  const Mat4f light = orthographic(-radius, radius, -radius, radius, 0.01f * radius, 4.0f * radius) * light_view;

  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_CULL_FACE);

  // 1. depth from the light
  glBindFramebuffer(GL_FRAMEBUFFER, r.shadow_fbo);
  glViewport(0, 0, kShadowMapSize, kShadowMapSize);
  glClear(GL_DEPTH_BUFFER_BIT);
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(2.0f, 4.0f);
  glUseProgram(r.depth);
  r.draw_items(list, Impl::Pass::kShadow, Mat4f::Identity(), light);
  glDisable(GL_POLYGON_OFFSET_FILL);

  // 2. the scene, opaque items first, then translucent ones over them
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, width, height);
  glClearColor(list.background.x(), list.background.y(), list.background.z(), 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glUseProgram(r.scene);
  // the shadow map's [-1, 1] cube to [0, 1] texture space is done in the shader
  glUniformMatrix4fv(r.u_light_matrix, 1, GL_FALSE, light.data());
  glUniform3fv(r.u_light_direction, 1, l.data());
  glUniform3fv(r.u_eye, 1, view.eye.data());
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, r.shadow_texture);
  glUniform1i(r.u_shadow_map, 0);
  const Mat4f vp = view.projection * view.view;
  r.draw_items(list, Impl::Pass::kOpaque, vp, light);
  if (std::any_of(list.items.begin(), list.items.end(), [](const DrawItem& i) { return i.colour.w() < 1.0f; })) {
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    // closed translucent shapes show their near faces only: back faces
    // blended in unsorted were seen as stripes through a block of wax
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
    r.draw_items(list, Impl::Pass::kTranslucent, vp, light);
    glDisable(GL_CULL_FACE);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
  }
  glBindVertexArray(0);
  glUseProgram(0);
}

}  // namespace falconry::engine
