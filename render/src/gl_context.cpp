#include "render/gl_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/osmesa.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "base/error.h"

namespace render {

namespace {

constexpr GLenum kGlRenderer = 0x1F01;
constexpr GLenum kGlVersion = 0x1F02;
using GetStringFn = const GLubyte* (*)(GLenum);

[[noreturn]] void fail(const std::string& what, const std::string& hint) {
  throw std::runtime_error("offscreen GL: " + what + (hint.empty() ? "" : " (" + hint + ")"));
}

const char* egl_error_name(EGLint e) {
  switch (e) {
    case EGL_SUCCESS:
      return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED:
      return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS:
      return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC:
      return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE:
      return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG:
      return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT:
      return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY:
      return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH:
      return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER:
      return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE:
      return "EGL_BAD_SURFACE";
    default:
      return "EGL error";
  }
}

[[noreturn]] void fail_egl(const std::string& call, const std::string& hint) {
  fail(call + " failed: " + egl_error_name(eglGetError()), hint);
}

constexpr const char* kEglHint =
    "EGL needs Mesa's EGL driver: apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri; "
    "or use --gl osmesa";
constexpr const char* kOsmesaHint =
    "OSMesa needs apt-get install libosmesa6 (Mesa < 25.1); "
    "or use --gl egl";

}  // namespace

GlBackend parse_gl_backend(const std::string& name) {
  if (name == "osmesa") return GlBackend::osmesa;
  if (name == "egl") return GlBackend::egl;
  throw rigmap::InputError("unknown GL back end '" + name + "': expected osmesa or egl");
}

const char* gl_backend_name(GlBackend backend) {
  return backend == GlBackend::osmesa ? "osmesa" : "egl";
}

struct GlContext::Impl {
  GlBackend backend = GlBackend::osmesa;
  OSMesaContext osmesa = nullptr;
  std::vector<unsigned char> osmesa_buffer;  // the unused default surface, 4 x 4 RGBA
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext egl = EGL_NO_CONTEXT;
  std::string renderer;
  std::string version;

  void create_osmesa() {
    // Newest core profile first: Mesa 22.3's llvmpipe gives 4.5; 3.3 is what the renderer needs.
    const int versions[][2] = {{4, 5}, {3, 3}};
    for (const auto& v : versions) {
      const int attribs[] = {OSMESA_FORMAT,
                             OSMESA_RGBA,
                             OSMESA_DEPTH_BITS,
                             0,
                             OSMESA_STENCIL_BITS,
                             0,
                             OSMESA_PROFILE,
                             OSMESA_CORE_PROFILE,
                             OSMESA_CONTEXT_MAJOR_VERSION,
                             v[0],
                             OSMESA_CONTEXT_MINOR_VERSION,
                             v[1],
                             0};
      osmesa = OSMesaCreateContextAttribs(attribs, nullptr);
      if (osmesa) break;
    }
    if (!osmesa) {
      fail("OSMesaCreateContextAttribs could not create an OpenGL 3.3 core profile context",
           kOsmesaHint);
    }
    osmesa_buffer.assign(4 * 4 * 4, 0);
    if (!OSMesaMakeCurrent(osmesa, osmesa_buffer.data(), GL_UNSIGNED_BYTE, 4, 4)) {
      fail("OSMesaMakeCurrent failed", kOsmesaHint);
    }
  }

  void create_egl() {
    auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    const char* client_ext = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!client_ext ||
        std::string(client_ext).find("EGL_MESA_platform_surfaceless") == std::string::npos) {
      fail("EGL client extension EGL_MESA_platform_surfaceless is not available", kEglHint);
    }
    if (!get_platform_display) fail("eglGetPlatformDisplayEXT is not available", kEglHint);
    display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (display == EGL_NO_DISPLAY) fail_egl("eglGetPlatformDisplay(SURFACELESS_MESA)", kEglHint);
    EGLint major = 0, minor = 0;
    if (!eglInitialize(display, &major, &minor)) {
      display = EGL_NO_DISPLAY;
      fail_egl("eglInitialize", kEglHint);
    }
    if (!eglBindAPI(EGL_OPENGL_API)) fail_egl("eglBindAPI(EGL_OPENGL_API)", kEglHint);
    const EGLint config_attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint num_configs = 0;
    if (!eglChooseConfig(display, config_attribs, &config, 1, &num_configs)) {
      fail_egl("eglChooseConfig", kEglHint);
    }
    const std::string display_ext = eglQueryString(display, EGL_EXTENSIONS);
    if (num_configs < 1) {
      if (display_ext.find("EGL_KHR_no_config_context") == std::string::npos) {
        fail("eglChooseConfig found no OpenGL config", kEglHint);
      }
      config = EGL_NO_CONFIG_KHR;
    }
    const int versions[][2] = {{4, 5}, {3, 3}};
    for (const auto& v : versions) {
      const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                        v[0],
                                        EGL_CONTEXT_MINOR_VERSION,
                                        v[1],
                                        EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                        EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                        EGL_NONE};
      egl = eglCreateContext(display, config, EGL_NO_CONTEXT, context_attribs);
      if (egl != EGL_NO_CONTEXT) break;
    }
    if (egl == EGL_NO_CONTEXT) {
      fail_egl("eglCreateContext (OpenGL 3.3 core profile)", kEglHint);
    }
    make_current();
  }

  void make_current() const {
    if (backend == GlBackend::osmesa) {
      if (!OSMesaMakeCurrent(osmesa, const_cast<unsigned char*>(osmesa_buffer.data()),
                             GL_UNSIGNED_BYTE, 4, 4)) {
        fail("OSMesaMakeCurrent failed", kOsmesaHint);
      }
    } else if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, egl)) {
      fail_egl("eglMakeCurrent (surfaceless; needs EGL_KHR_surfaceless_context)", kEglHint);
    }
  }

  void* proc(const char* name) const {
    if (backend == GlBackend::osmesa) {
      return reinterpret_cast<void*>(OSMesaGetProcAddress(name));
    }
    return reinterpret_cast<void*>(eglGetProcAddress(name));
  }

  void release() {
    if (osmesa) {
      OSMesaDestroyContext(osmesa);
      osmesa = nullptr;
    }
    if (display != EGL_NO_DISPLAY) {
      eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      if (egl != EGL_NO_CONTEXT) eglDestroyContext(display, egl);
      eglTerminate(display);
      egl = EGL_NO_CONTEXT;
      display = EGL_NO_DISPLAY;
    }
  }
};

GlContext::GlContext(GlBackend backend) : impl_(std::make_unique<Impl>()) {
  impl_->backend = backend;
  try {
    if (backend == GlBackend::osmesa) {
      impl_->create_osmesa();
    } else {
      impl_->create_egl();
    }
    auto get_string = reinterpret_cast<GetStringFn>(impl_->proc("glGetString"));
    if (!get_string) fail("glGetString could not be loaded", "");
    const GLubyte* r = get_string(kGlRenderer);
    const GLubyte* v = get_string(kGlVersion);
    if (!r || !v) fail("glGetString(GL_RENDERER / GL_VERSION) returned null", "");
    impl_->renderer = reinterpret_cast<const char*>(r);
    impl_->version = reinterpret_cast<const char*>(v);
  } catch (...) {
    impl_->release();
    throw;
  }
}

GlContext::~GlContext() { impl_->release(); }

void* GlContext::get_proc_address(const char* name) const { return impl_->proc(name); }
void GlContext::make_current() const { impl_->make_current(); }
void GlContext::ensure_current() const {
  const bool current = impl_->backend == GlBackend::osmesa
                           ? OSMesaGetCurrentContext() == impl_->osmesa
                           : eglGetCurrentContext() == impl_->egl;
  if (!current) impl_->make_current();
}
GlBackend GlContext::backend() const { return impl_->backend; }
const std::string& GlContext::renderer() const { return impl_->renderer; }
const std::string& GlContext::version() const { return impl_->version; }
std::string GlContext::renderer_string() const { return impl_->renderer + " | " + impl_->version; }

}  // namespace render
