#include "render/context/headless_context.h"

#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <cstdlib>
#include <cstring>
#include <vector>

#include "io/core/error.h"

namespace ulr {

struct HeadlessContext::State {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  std::string platform;
};

namespace {

bool HasExtension(const char* list, const char* name) {
  if (list == nullptr) return false;
  const size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n) {
    const bool starts = p == list || p[-1] == ' ';
    const bool ends = p[n] == '\0' || p[n] == ' ';
    if (starts && ends) return true;
  }
  return false;
}

std::string EglErrorName(EGLint error) {
  switch (error) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    default: return StrCat("EGL error ", error);
  }
}

// Tries to make a GL 4.5 core context on `display`; returns an explanation on failure.
std::string TryCreateContext(EGLDisplay display, HeadlessContext::State& state) {
  if (display == EGL_NO_DISPLAY) return "no display";
  EGLint major = 0, minor = 0;
  if (!eglInitialize(display, &major, &minor)) {
    return "eglInitialize failed: " + EglErrorName(eglGetError());
  }
  const char* extensions = eglQueryString(display, EGL_EXTENSIONS);
  if (!HasExtension(extensions, "EGL_KHR_surfaceless_context")) {
    return "no EGL_KHR_surfaceless_context";
  }
  if (!eglBindAPI(EGL_OPENGL_API)) return "OpenGL API not supported by this EGL";

  EGLConfig config = nullptr;
  EGLint count = 0;
  const EGLint config_attributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE,
                                      EGL_PBUFFER_BIT, EGL_NONE};
  if (!eglChooseConfig(display, config_attributes, &config, 1, &count) || count == 0) {
    const EGLint any_surface[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    if (!eglChooseConfig(display, any_surface, &config, 1, &count) || count == 0) {
      if (!HasExtension(extensions, "EGL_KHR_no_config_context")) return "no OpenGL config";
      config = EGL_NO_CONFIG_KHR;
    }
  }
  const EGLint context_attributes[] = {EGL_CONTEXT_MAJOR_VERSION, 4,
                                       EGL_CONTEXT_MINOR_VERSION, 5,
                                       EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                       EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                       EGL_NONE};
  EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, context_attributes);
  if (context == EGL_NO_CONTEXT) {
    return "no OpenGL 4.5 core context: " + EglErrorName(eglGetError());
  }
  if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
    const std::string why = EglErrorName(eglGetError());
    eglDestroyContext(display, context);
    return "eglMakeCurrent failed: " + why;
  }
  if (epoxy_gl_version() < 45) {
    eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display, context);
    return StrCat("context reports OpenGL ", epoxy_gl_version() / 10, ".",
                  epoxy_gl_version() % 10, ", need 4.5");
  }
  state.display = display;
  state.context = context;
  return "";
}

struct Device {
  EGLDeviceEXT handle;
  bool hardware;
  std::string extensions;
};

std::vector<Device> ListDevices() {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!HasExtension(client, "EGL_EXT_device_enumeration") &&
      !HasExtension(client, "EGL_EXT_device_base")) {
    return {};
  }
  EGLint count = 0;
  if (!eglQueryDevicesEXT(0, nullptr, &count) || count <= 0) return {};
  std::vector<EGLDeviceEXT> handles(static_cast<size_t>(count));
  eglQueryDevicesEXT(count, handles.data(), &count);
  std::vector<Device> devices;
  for (EGLint i = 0; i < count; ++i) {
    const char* ext = eglQueryDeviceStringEXT(handles[i], EGL_EXTENSIONS);
    const std::string list = ext ? ext : "";
    // Mesa marks its CPU device; NVIDIA exposes CUDA/DRM device extensions.
    const bool software = HasExtension(ext, "EGL_MESA_device_software");
    devices.push_back({handles[i], !software, list});
  }
  return devices;
}

std::string TryDevice(const Device& device, HeadlessContext::State& state) {
  EGLDisplay display = eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, device.handle, nullptr);
  return TryCreateContext(display, state);
}

std::string TrySurfaceless(HeadlessContext::State& state) {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!HasExtension(client, "EGL_MESA_platform_surfaceless")) {
    return "EGL_MESA_platform_surfaceless not available";
  }
  EGLDisplay display =
      eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  return TryCreateContext(display, state);
}

}  // namespace

HeadlessContext::HeadlessContext(const HeadlessContextOptions& options)
    : state_(std::make_unique<State>()) {
  std::string platform = options.platform;
  if (platform == "auto") {
    if (const char* env = std::getenv("ULR_EGL_PLATFORM"); env && *env) platform = env;
  }
  if (platform != "auto" && platform != "device" && platform != "surfaceless") {
    throw Error(StrCat("unknown EGL platform '", platform, "' (auto, device, surfaceless)"));
  }
  std::vector<std::string> attempts;
  const auto done = [&](const std::string& name, const std::string& why) {
    if (why.empty()) {
      state_->platform = name;
      return true;
    }
    attempts.push_back(name + ": " + why);
    return false;
  };

  const std::vector<Device> devices = ListDevices();
  if (platform == "auto" || platform == "device") {
    for (size_t i = 0; i < devices.size(); ++i) {
      const bool chosen = options.device_index >= 0
                              ? static_cast<int>(i) == options.device_index
                              : devices[i].hardware;
      if (chosen && done(StrCat("EGL device ", i), TryDevice(devices[i], *state_))) return;
    }
  }
  if (platform == "auto" || platform == "surfaceless") {
    if (done("EGL surfaceless", TrySurfaceless(*state_))) return;
  }
  if (platform == "auto" || (platform == "device" && options.device_index < 0)) {
    for (size_t i = 0; i < devices.size(); ++i) {
      if (!devices[i].hardware &&
          done(StrCat("EGL device ", i, " (software)"), TryDevice(devices[i], *state_))) {
        return;
      }
    }
  }
  std::string report;
  for (const std::string& a : attempts) report += "\n  " + a;
  if (attempts.empty()) report = "\n  no EGL platform or device to try";
  throw Error("cannot create a headless OpenGL 4.5 core context; tried:" + report +
              "\n(install Mesa's EGL and llvmpipe: libegl1-mesa, libgl1-mesa-dri; or an NVIDIA "
              "driver with EGL)");
}

HeadlessContext::~HeadlessContext() {
  if (state_->context != EGL_NO_CONTEXT) {
    if (eglGetCurrentContext() == state_->context) {
      eglMakeCurrent(state_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    }
    eglDestroyContext(state_->display, state_->context);
  }
  // No eglTerminate: EGL displays are per-process singletons, not reference counted,
  // and another HeadlessContext may still be using the same one.
}

void HeadlessContext::MakeCurrent() const {
  if (!eglMakeCurrent(state_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, state_->context)) {
    throw Error("eglMakeCurrent failed: " + EglErrorName(eglGetError()));
  }
}

std::string HeadlessContext::Description() const {
  const auto text = [](GLenum name) {
    const GLubyte* s = glGetString(name);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  return StrCat(state_->platform, "; OpenGL ", text(GL_VERSION), "; ", text(GL_RENDERER));
}

}  // namespace ulr
