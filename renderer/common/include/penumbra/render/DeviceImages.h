#pragma once

#include "penumbra/render/Export.h"
// An optional capability of a renderer whose frames can stay in device memory (the CUDA
// renderer): it renders into a device image on the render thread, and copies that image into a
// registered GL pixel buffer on the thread where the buffer's GL context is current, so that the
// frame never visits host memory (CUDA-GL interop: the GL context must be current for mapping,
// which the render thread's is not). No CUDA or GL type appears here.
#include <memory>

#include "penumbra/render/Renderer.h"

namespace penumbra::render {

// A finished frame in device memory: RGBA8 composited over params.background, rows top-down.
class PENUMBRA_RENDER_EXPORT DeviceImage {
  public:
    virtual ~DeviceImage() = default;
    virtual int width() const = 0;
    virtual int height() const = 0;
};

// A GL pixel buffer object registered for copies from device images.
class PENUMBRA_RENDER_EXPORT PixelBufferTarget {
  public:
    virtual ~PixelBufferTarget() = default;
    virtual int width() const = 0;
    virtual int height() const = 0;
};

class PENUMBRA_RENDER_EXPORT DeviceImageRendering {
  public:
    virtual ~DeviceImageRendering() = default;
    // Renders the frame and keeps it on the device (any thread; honours the cancel flag: a
    // cancelled frame comes back null with stats.cancelled set). The image stays valid while the
    // caller holds it, whatever is rendered meanwhile.
    virtual std::shared_ptr<const DeviceImage> renderDeviceImage(const Scene& scene, int width,
                                                                 int height,
                                                                 RenderStats& stats) = 0;
    // Registers GL buffer object `glBuffer` (at least width × height × 4 bytes) as a target; its
    // GL context must be current. Throws RenderError where that is impossible (a software GL such
    // as llvmpipe, another GPU's context): the caller then copies frames through host memory.
    virtual std::unique_ptr<PixelBufferTarget> registerPixelBuffer(unsigned int glBuffer, int width,
                                                                   int height) = 0;
    // Copies a device image of the target's size into it; the target's GL context must be
    // current. Throws RenderError.
    virtual void copyToPixelBuffer(const DeviceImage& image, PixelBufferTarget& target) = 0;
};

}  // namespace penumbra::render
