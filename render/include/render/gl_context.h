#pragma once
// An offscreen OpenGL context (core profile 3.3 or newer), with no window and no display.
//
// Two back ends behind one interface:
//   osmesa  Mesa's off-screen library (libOSMesa, llvmpipe on the CPU). The default: on Debian 12
//           (Mesa 22.3) it needs nothing but libosmesa6. Mesa 25.1 removed OSMesa.
//   egl     EGL with Mesa's surfaceless platform (EGL_PLATFORM_SURFACELESS_MESA): llvmpipe, or a
//           real GPU's Mesa driver where the node has one.
// Rendering goes into framebuffer objects (see Renderer); the context's own surface is unused.
//
// The context is current on the thread that created it; every GL call must come from that
// thread. Non-copyable and non-movable: the destructor releases the context.

#include <memory>
#include <string>

namespace render {

enum class GlBackend { osmesa, egl };

// "osmesa" or "egl" -> GlBackend; throws std::invalid_argument naming the accepted values.
GlBackend parse_gl_backend(const std::string& name);
const char* gl_backend_name(GlBackend backend);

class GlContext {
 public:
  // Creates the context and makes it current. Throws std::runtime_error naming the call that
  // failed and what to install (libosmesa6, libegl-mesa0) when a step fails.
  explicit GlContext(GlBackend backend = GlBackend::osmesa);
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  // Address of a GL entry point (core or extension), or nullptr.
  void* get_proc_address(const char* name) const;
  // Makes the context current on the calling thread (it is current after construction).
  void make_current() const;
  // make_current() only when another (or no) context is current: the Renderer calls this
  // before its GL work, so several contexts can live in one thread.
  void ensure_current() const;

  GlBackend backend() const;
  const std::string& renderer() const;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  const std::string& version() const;   // GL_VERSION, e.g. "4.5 (Core Profile) Mesa 22.3.6"
  // "GL_RENDERER | GL_VERSION": what golden metadata records and compares.
  std::string renderer_string() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace render
