#include "prospec/sim/egl_context.h"

// Newer eglplatform.h include the X11 headers unless told not to: no window here, and the GPU
// machine has no X11 headers.
#define EGL_NO_X11
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/gl.h>
#include <dlfcn.h>

#include <cstdio>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "prospec/sim/mesa_loading.h"

namespace prospec::sim {

// The EGL entry points, resolved once from libEGL.so.1 loaded at run time (RTLD_LOCAL).
struct EglContext::Api {
  void* library = nullptr;
  PFNEGLGETPROCADDRESSPROC get_proc_address = nullptr;
  PFNEGLGETERRORPROC get_error = nullptr;
  PFNEGLQUERYSTRINGPROC query_string = nullptr;
  PFNEGLINITIALIZEPROC initialize = nullptr;
  PFNEGLBINDAPIPROC bind_api = nullptr;
  PFNEGLCHOOSECONFIGPROC choose_config = nullptr;
  PFNEGLCREATECONTEXTPROC create_context = nullptr;
  PFNEGLDESTROYCONTEXTPROC destroy_context = nullptr;
  PFNEGLMAKECURRENTPROC make_current = nullptr;
  PFNEGLGETCURRENTCONTEXTPROC get_current_context = nullptr;
  // Extensions (null when the implementation lacks them).
  PFNEGLGETPLATFORMDISPLAYEXTPROC get_platform_display = nullptr;
  PFNEGLQUERYDEVICESEXTPROC query_devices = nullptr;
  PFNEGLQUERYDEVICESTRINGEXTPROC query_device_string = nullptr;
  std::string error;  // why loading failed (empty when it worked)
};

namespace {

using Api = EglContext::Api;

template <typename F>
void resolve(void* library, const char* name, F& function, std::string& error) {
  function = reinterpret_cast<F>(dlsym(library, name));
  if (!function && error.empty()) error = std::string("libEGL has no ") + name;
}

Api load_api() {
  Api a;
  // libglvnd's libEGL loads the vendor library itself, without RTLD_DEEPBIND: load Mesa's first,
  // deep-bound, and libglvnd finds it loaded (mesa_loading.h). Where there is no Mesa EGL (an
  // NVIDIA-only machine) this fails and changes nothing.
  if (mesa_needs_deep_binding())
    dlopen("libEGL_mesa.so.0", mesa_dlopen_flags(RTLD_NOW | RTLD_LOCAL));
  a.library = dlopen("libEGL.so.1", RTLD_NOW | RTLD_LOCAL);
  if (!a.library) {
    a.error = std::string("cannot load libEGL.so.1 (Debian: libegl1): ") + dlerror();
    return a;
  }
  resolve(a.library, "eglGetProcAddress", a.get_proc_address, a.error);
  resolve(a.library, "eglGetError", a.get_error, a.error);
  resolve(a.library, "eglQueryString", a.query_string, a.error);
  resolve(a.library, "eglInitialize", a.initialize, a.error);
  resolve(a.library, "eglBindAPI", a.bind_api, a.error);
  resolve(a.library, "eglChooseConfig", a.choose_config, a.error);
  resolve(a.library, "eglCreateContext", a.create_context, a.error);
  resolve(a.library, "eglDestroyContext", a.destroy_context, a.error);
  resolve(a.library, "eglMakeCurrent", a.make_current, a.error);
  resolve(a.library, "eglGetCurrentContext", a.get_current_context, a.error);
  if (!a.error.empty()) return a;
  a.get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      a.get_proc_address("eglGetPlatformDisplayEXT"));
  a.query_devices =
      reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(a.get_proc_address("eglQueryDevicesEXT"));
  a.query_device_string = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(
      a.get_proc_address("eglQueryDeviceStringEXT"));
  return a;
}

bool has_extension(const char* list, const std::string& name) {
  if (!list) return false;
  const std::string padded = " " + std::string(list) + " ";
  return padded.find(" " + name + " ") != std::string::npos;
}

std::string hex_error(const Api& api) {
  char text[16];
  std::snprintf(text, sizeof(text), "0x%04x", static_cast<unsigned>(api.get_error()));
  return text;
}

// A display on which a context was made current, kept initialised for the life of the process:
// eglTerminate is not reference-counted, so one renderer's terminate would end the others'.
struct Display {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLConfig config = nullptr;  // EGL_NO_CONFIG_KHR when the display has no fitting config
  std::string platform;
};

// Initialises `display` and makes a first context current on it; empty on success, else why not.
std::string try_display(const Api& api, EGLDisplay display, Display& out, EGLContext& context) {
  if (display == EGL_NO_DISPLAY) return "no display (" + hex_error(api) + ")";
  EGLint major = 0, minor = 0;
  if (!api.initialize(display, &major, &minor)) return "eglInitialize " + hex_error(api);
  const char* extensions = api.query_string(display, EGL_EXTENSIONS);
  if (!has_extension(extensions, "EGL_KHR_surfaceless_context"))
    return "no EGL_KHR_surfaceless_context";
  if (!api.bind_api(EGL_OPENGL_API)) return "no desktop OpenGL (" + hex_error(api) + ")";
  const EGLint attributes[] = {EGL_SURFACE_TYPE,
                               EGL_PBUFFER_BIT,
                               EGL_RENDERABLE_TYPE,
                               EGL_OPENGL_BIT,
                               EGL_RED_SIZE,
                               8,
                               EGL_GREEN_SIZE,
                               8,
                               EGL_BLUE_SIZE,
                               8,
                               EGL_ALPHA_SIZE,
                               8,
                               EGL_DEPTH_SIZE,
                               24,
                               EGL_STENCIL_SIZE,
                               8,
                               EGL_NONE};
  EGLConfig config = nullptr;
  EGLint count = 0;
  if (!api.choose_config(display, attributes, &config, 1, &count) || count < 1) {
    // Mesa's surfaceless platform may offer no config; a config-less context still works.
    if (!has_extension(extensions, "EGL_KHR_no_config_context")) return "no RGBA8/D24S8 config";
    config = EGL_NO_CONFIG_KHR;
  }
  // The default attributes give a compatibility-profile context: MuJoCo 2.2 draws with the
  // legacy fixed-function API.
  context = api.create_context(display, config, EGL_NO_CONTEXT, nullptr);
  if (context == EGL_NO_CONTEXT) return "eglCreateContext " + hex_error(api);
  if (!api.make_current(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
    const std::string why = "eglMakeCurrent " + hex_error(api);
    api.destroy_context(display, context);
    context = EGL_NO_CONTEXT;
    return why;
  }
  out.display = display;
  out.config = config;
  return "";
}

// Finds the display: a GPU device first (not Mesa's software device), then Mesa surfaceless.
// Returns the first context, current, or throws with every attempt's reason.
EGLContext find_display(const Api& api, Display& out) {
  const char* client = api.query_string(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  std::string reasons;
  EGLContext context = EGL_NO_CONTEXT;
  if (api.get_platform_display && api.query_devices && api.query_device_string &&
      has_extension(client, "EGL_EXT_platform_device")) {
    EGLDeviceEXT devices[16];
    EGLint n = 0;
    if (api.query_devices(16, devices, &n)) {
      for (EGLint i = 0; i < n; ++i) {
        const char* device_extensions = api.query_device_string(devices[i], EGL_EXTENSIONS);
        if (has_extension(device_extensions, "EGL_MESA_device_software")) continue;
        const std::string why =
            try_display(api, api.get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr),
                        out, context);
        if (why.empty()) {
          out.platform = "device " + std::to_string(i);
          return context;
        }
        reasons += "; device " + std::to_string(i) + ": " + why;
      }
    }
  }
  if (api.get_platform_display && has_extension(client, "EGL_MESA_platform_surfaceless")) {
    const std::string why = try_display(
        api, api.get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr),
        out, context);
    if (why.empty()) {
      out.platform = "surfaceless";
      return context;
    }
    reasons += "; surfaceless: " + why;
  }
  if (reasons.empty())
    reasons = "; neither EGL_EXT_platform_device nor EGL_MESA_platform_surfaceless";
  throw std::runtime_error("no EGL display with a desktop GL context" + reasons);
}

}  // namespace

EglContext::EglContext() {
  static const Api api = load_api();
  if (!api.error.empty()) throw std::runtime_error(api.error);
  api_ = &api;
  static std::mutex mutex;
  static Display display;  // found by the first context that worked
  std::lock_guard<std::mutex> lock(mutex);
  if (display.display == EGL_NO_DISPLAY) {
    context_ = find_display(api, display);
    // MuJoCo finds eglGetProcAddress only in the global scope: move libEGL there now that it
    // works (a failed attempt stays local, so OSMesa remains usable after it).
    if (!dlopen("libEGL.so.1", RTLD_NOW | RTLD_NOLOAD | RTLD_GLOBAL))
      throw std::runtime_error(std::string("cannot make libEGL global: ") + dlerror());
  } else {
    api.bind_api(EGL_OPENGL_API);
    context_ = api.create_context(display.display, display.config, EGL_NO_CONTEXT, nullptr);
    if (context_ == EGL_NO_CONTEXT) throw std::runtime_error("eglCreateContext " + hex_error(api));
  }
  display_ = display.display;
  make_current();
  const auto get_string =
      reinterpret_cast<decltype(&glGetString)>(api.get_proc_address("glGetString"));
  const auto* renderer = get_string ? get_string(GL_RENDERER) : nullptr;
  description_ = "EGL " + display.platform + ", " +
                 (renderer ? reinterpret_cast<const char*>(renderer) : "unknown renderer");
}

EglContext::~EglContext() {
  if (api_->get_current_context() == context_)
    api_->make_current(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  api_->destroy_context(display_, context_);
}

void EglContext::make_current() {
  if (api_->get_current_context() == context_) return;
  if (!api_->make_current(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
    throw std::runtime_error("eglMakeCurrent " + hex_error(*api_));
}

}  // namespace prospec::sim
