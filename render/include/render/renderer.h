#pragma once
// Draws a rig::Mesh into an offscreen multisampled framebuffer and reads it back.
//
// The pipeline (shaders, framebuffers, vertex arrays) is built once in the constructor. The
// mesh's topology (triangles grouped by material) is uploaded on the first draw, or by
// set_topology; after that each draw uploads only positions and normals (glBufferSubData).
//
//   render::GlContext gl(render::GlBackend::osmesa);
//   render::Renderer renderer(gl, {512, 512});
//   render::Camera camera = render::frame_camera(neutral, renderer.aspect(), {});
//   render::Image image;
//   for (...) { renderer.draw(evaluator.evaluate(params), camera, look); renderer.read(image); }

#include <memory>
#include <vector>

#include "render/camera.h"
#include "render/gl_context.h"
#include "render/image.h"
#include "render/look.h"
#include "rig/mesh.h"

namespace render {

struct RendererOptions {
  int width = 512;
  int height = 512;
  int samples = 4;  // MSAA samples (1 = none); clamped to what the driver allows
};

class Renderer {
 public:
  // `context` must outlive the renderer and be current on the calling thread. Throws
  // std::runtime_error naming the GL call or shader stage that failed.
  Renderer(const GlContext& context, const RendererOptions& options);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Uploads the triangles of `mesh` (#F x 3 indices grouped by face_material). Called by the
  // first draw; call it again only when the topology changes.
  void set_topology(const rig::Mesh& mesh);

  // The baked ambient occlusion of the topology's vertices (render/occlusion.h; #V values, 1
  // open), which the studio look (Look::studio) darkens the light by; empty: none (every vertex
  // open). Kept until set again; a count other than the topology's is refused by draw.
  void set_occlusion(const std::vector<float>& occlusion);

  // Draws `mesh` (same vertex and face counts as the topology; vertex normals as given) and
  // resolves the multisampled image. With `vertex_colors` (one display colour per vertex, an
  // error view) the surface shows those colours, interpolated and lit only by the key light
  // (60% facing away from it), instead of its materials. Throws std::invalid_argument on a count
  // mismatch.
  void draw(const rig::Mesh& mesh, const Camera& camera, const Look& look,
            const std::vector<Color>* vertex_colors = nullptr);

  // Reads the last drawn image back into `out` (resized to width x height, rows top first).
  void read(Image& out);

  // draw + read into a new image.
  Image render(const rig::Mesh& mesh, const Camera& camera, const Look& look,
               const std::vector<Color>* vertex_colors = nullptr);

  int width() const;
  int height() const;
  int samples() const;  // the MSAA sample count in use
  float aspect() const { return static_cast<float>(width()) / static_cast<float>(height()); }

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace render
