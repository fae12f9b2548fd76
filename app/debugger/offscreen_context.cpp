#include "app/debugger/offscreen_context.h"

#include <GL/osmesa.h>

#include "sim/error.h"

namespace toponav::app {

struct OffscreenContext::Impl {
  OSMesaContext ctx = nullptr;
  std::vector<unsigned char> buffer;  //!< RGBA, bottom-up (GL's order)
  ~Impl() {
    if (ctx) OSMesaDestroyContext(ctx);
  }
};

OffscreenContext::OffscreenContext(int width, int height) : impl_(std::make_unique<Impl>()), width_(width), height_(height) {
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_STENCIL_BITS, 0,
                         OSMESA_PROFILE, OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 3,
                         OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
  impl_->ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!impl_->ctx) throw sim::Error("osmesa", "cannot create a GL 3.3 core context");
  impl_->buffer.resize(static_cast<size_t>(width) * height * 4);
  if (!OSMesaMakeCurrent(impl_->ctx, impl_->buffer.data(), GL_UNSIGNED_BYTE, width, height))
    throw sim::Error("osmesa", "cannot make the context current");
}

OffscreenContext::~OffscreenContext() = default;

GlProcLoader OffscreenContext::proc_loader() {
  return [](const char* name) -> GlProc { return OSMesaGetProcAddress(name); };
}

}  // namespace toponav::app
