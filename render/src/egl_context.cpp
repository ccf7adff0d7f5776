// Headless OpenGL 3.3 core through EGL (libepoxy dispatch). Order of preference:
//   1. EGL_EXT_platform_device: a hardware device first, Mesa's software device (llvmpipe) last;
//   2. EGL_MESA_platform_surfaceless;
//   3. the default display.
// MOCK3D_EGL_PLATFORM=device|surfaceless|default forces one; MOCK3D_EGL_DEVICE=<index>|software
// picks the device. The context is made current without a surface (EGL_KHR_surfaceless_context);
// all rendering goes to framebuffer objects.
#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "mock3d/core/error.h"
#include "mock3d/render/context.h"

namespace mock3d::render {
namespace {

const char* kFixIt = "install Mesa's EGL (sudo apt-get install libegl-mesa0 libgl1-mesa-dri) or a GPU driver with EGL";

std::string env(const char* name) {
  const char* v = std::getenv(name);
  return v ? std::string(v) : std::string();
}

bool has_client_ext(const char* ext) { return epoxy_has_egl_extension(EGL_NO_DISPLAY, ext); }

struct Candidate {
  EGLDisplay display = EGL_NO_DISPLAY;
  std::string label;
};

std::vector<Candidate> device_displays(const std::string& want) {
  std::vector<Candidate> out;
  if (!has_client_ext("EGL_EXT_device_enumeration") || !has_client_ext("EGL_EXT_platform_device")) return out;
  EGLDeviceEXT devices[16];
  EGLint n = 0;
  if (!eglQueryDevicesEXT(16, devices, &n) || n <= 0) return out;
  std::vector<Candidate> hardware, software;
  for (EGLint i = 0; i < n; ++i) {
    const char* exts = eglQueryDeviceStringEXT(devices[i], EGL_EXTENSIONS);
    const bool is_soft = exts && std::strstr(exts, "EGL_MESA_device_software");
    if (!want.empty() && want != "software" && want != std::to_string(i)) continue;
    if (want == "software" && !is_soft) continue;
    EGLDisplay d = eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
    if (d == EGL_NO_DISPLAY) continue;
    Candidate c{d, "EGL device " + std::to_string(i) + (is_soft ? " (software)" : "")};
    (is_soft ? software : hardware).push_back(c);
  }
  out = hardware;
  out.insert(out.end(), software.begin(), software.end());
  return out;
}

class EglContext final : public GLContext {
 public:
  EglContext() {
    const std::string platform = env("MOCK3D_EGL_PLATFORM");
    const std::string device = env("MOCK3D_EGL_DEVICE");
    if (!platform.empty() && platform != "device" && platform != "surfaceless" && platform != "default")
      fail("MOCK3D_EGL_PLATFORM", "\"" + platform + "\" is not one of device, surfaceless, default");

    std::vector<Candidate> candidates;
    if (platform.empty() || platform == "device") candidates = device_displays(device);
    if ((platform.empty() || platform == "surfaceless") && has_client_ext("EGL_MESA_platform_surfaceless")) {
      EGLDisplay d = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
      if (d != EGL_NO_DISPLAY) candidates.push_back({d, "EGL surfaceless"});
    }
    if (platform.empty() || platform == "default") {
      EGLDisplay d = eglGetDisplay(EGL_DEFAULT_DISPLAY);
      if (d != EGL_NO_DISPLAY) candidates.push_back({d, "EGL default display"});
    }
    if (candidates.empty())
      fail("EGL", "no display found" + (device.empty() ? std::string() : " for MOCK3D_EGL_DEVICE=" + device) + "; " + kFixIt);

    // MOCK3D_REQUIRE_GPU=1 (make bench-gpu, a farm's GPU nodes): a software device is refused.
    const bool need_gpu = env("MOCK3D_REQUIRE_GPU") == "1";
    std::string tried, software;
    for (const Candidate& c : candidates) {
      if (try_init(c)) {
        if (!need_gpu || !software_) return;
        software += (software.empty() ? "" : ", ") + description_;
        release();
        continue;
      }
      tried += (tried.empty() ? "" : ", ") + c.label;
    }
    if (need_gpu)
      fail("MOCK3D_REQUIRE_GPU", "no hardware GPU: only software rendering (" + (software.empty() ? tried : software) +
                                     "); install the GPU's OpenGL driver, or unset MOCK3D_REQUIRE_GPU for llvmpipe");
    fail("EGL", "no OpenGL 3.3 core context on " + tried + "; " + kFixIt);
  }

  void release() {
    if (display_ == EGL_NO_DISPLAY) return;
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
    eglTerminate(display_);
    display_ = EGL_NO_DISPLAY;
    context_ = EGL_NO_CONTEXT;
  }

  ~EglContext() override { release(); }

  void make_current() override {
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) fail("EGL", "cannot make the context current");
  }
  std::string description() const override { return description_; }
  bool is_software() const override { return software_; }

 private:
  bool try_init(const Candidate& c) {
    EGLint major = 0, minor = 0;
    if (!eglInitialize(c.display, &major, &minor)) return false;
    if (!eglBindAPI(EGL_OPENGL_API)) return false;
    const EGLint config_attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint n = 0;
    const bool no_config = epoxy_has_egl_extension(c.display, "EGL_KHR_no_config_context");
    if (!eglChooseConfig(c.display, config_attribs, &config, 1, &n) || n < 1) {
      if (!no_config) return false;
      config = nullptr;  // EGL_NO_CONFIG_KHR
    }
    const EGLint ctx_attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                                  EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    EGLContext ctx = eglCreateContext(c.display, config, EGL_NO_CONTEXT, ctx_attribs);
    if (ctx == EGL_NO_CONTEXT) return false;
    if (!eglMakeCurrent(c.display, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx)) {
      eglDestroyContext(c.display, ctx);
      return false;
    }
    display_ = c.display;
    context_ = ctx;
    const char* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    const char* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    const std::string r = renderer ? renderer : "unknown renderer";
    software_ = r.find("llvmpipe") != std::string::npos || r.find("softpipe") != std::string::npos ||
                r.find("swrast") != std::string::npos || r.find("Software") != std::string::npos;
    description_ = c.label + " (" + r + "), OpenGL " + (version ? version : "?");
    return true;
  }

  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
  std::string description_;
  bool software_ = false;
};

}  // namespace

std::unique_ptr<GLContext> create_headless_context() { return std::make_unique<EglContext>(); }

}  // namespace mock3d::render
