// Interop, headless, through EGL on the NVIDIA driver, the way the 3D view uses it: the CUDA
// renderer keeps a frame in device memory (renderDeviceImage), copies it into a registered GL
// pixel buffer (copyToPixelBuffer, with the GL context current); GL then reads the buffer back
// (glGetBufferSubData) and also uploads it into a texture (glTexSubImage2D from the bound unpack
// buffer, read back with glGetTexImage). Both must equal the CUDA-only image byte for byte.
#define GL_GLEXT_PROTOTYPES 1
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <vector>

#include "DeviceToRun.h"
#include "GpuScenes.h"
#include "penumbra/render/CudaRenderer.h"

using namespace penumbra::render;
using namespace penumbra::render::gpu;

namespace {

bool makeHeadlessContext() {
    auto queryDevices =
        reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
    auto platformDisplay = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!queryDevices || !platformDisplay) {
        std::printf("EGL device extensions missing\n");
        return false;
    }
    EGLDeviceEXT devices[8];
    EGLint count = 0;
    if (!queryDevices(8, devices, &count) || count == 0) {
        std::printf("no EGL device\n");
        return false;
    }
    EGLDisplay display = platformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[0], nullptr);
    EGLint major = 0, minor = 0;
    if (!eglInitialize(display, &major, &minor)) {
        std::printf("eglInitialize failed: 0x%x\n", eglGetError());
        return false;
    }
    const EGLint configAttributes[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE,
                                       EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config;
    EGLint configs = 0;
    eglChooseConfig(display, configAttributes, &config, 1, &configs);
    const EGLint surfaceAttributes[] = {EGL_WIDTH, 16, EGL_HEIGHT, 16, EGL_NONE};
    EGLSurface surface = eglCreatePbufferSurface(display, config, surfaceAttributes);
    eglBindAPI(EGL_OPENGL_API);
    EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, nullptr);
    if (!eglMakeCurrent(display, surface, surface, context)) {
        std::printf("eglMakeCurrent failed: 0x%x\n", eglGetError());
        return false;
    }
    std::printf("EGL %d.%d (%s), GL %s | %s\n", major, minor, eglQueryString(display, EGL_VENDOR),
                glGetString(GL_RENDERER), glGetString(GL_VERSION));
    return true;
}

int countDifferent(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b) {
    int different = 0;
    for (std::size_t i = 0; i + 3 < a.size(); i += 4)
        different += std::memcmp(&a[i], &b[i], 4) != 0;
    return different;
}

}  // namespace

int main() {
    if (!deviceToRun()) return kSkipped;
    if (!makeHeadlessContext()) return 1;
    const int width = 1280, height = 720;
    const glm::ivec3 dims{128, 112, 96};
    const auto voxels = volumeU8(dims);
    Scene scene = seismicTestScene(dims, VoxelFormat::UInt8, voxels.data());
    scene.camera = viewing(dims, 35, 25, false);
    scene.params.background = {0.1f, 0.12f, 0.15f};
    CudaRenderer cuda;

    std::vector<uint8_t> reference;
    cuda.renderRgba8(scene, width, height, reference);

    GLuint pbo = 0;
    glGenBuffers(1, &pbo);
    glBindBuffer(GL_PIXEL_UNPACK_BUFFER, pbo);
    glBufferData(GL_PIXEL_UNPACK_BUFFER, static_cast<GLsizeiptr>(width) * height * 4, nullptr,
                 GL_STREAM_DRAW);
    int failures = 0;
    try {
        const auto target = cuda.registerPixelBuffer(pbo, width, height);
        std::printf(
            "interop path: device frame copied into GL pixel buffer %u "
            "(cudaGraphicsGLRegisterBuffer)\n",
            pbo);
        RenderStats stats;
        auto frame = cuda.renderDeviceImage(scene, width, height, stats);
        cuda.copyToPixelBuffer(*frame, *target);
        std::vector<uint8_t> fromBuffer(reference.size());
        glGetBufferSubData(GL_PIXEL_UNPACK_BUFFER, 0, static_cast<GLsizeiptr>(fromBuffer.size()),
                           fromBuffer.data());
        const int bufferDifferences = countDifferent(reference, fromBuffer);
        std::printf("pixel buffer vs CUDA-only image: %d of %d pixels differ\n", bufferDifferences,
                    width * height);
        failures += bufferDifferences != 0;

        GLuint texture = 0;
        glGenTextures(1, &texture);
        glBindTexture(GL_TEXTURE_2D, texture);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                     nullptr);
        glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE,
                        nullptr);  // from the PBO
        glBindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);
        std::vector<uint8_t> fromTexture(reference.size());
        glGetTexImage(GL_TEXTURE_2D, 0, GL_RGBA, GL_UNSIGNED_BYTE, fromTexture.data());
        const int textureDifferences = countDifferent(reference, fromTexture);
        std::printf(
            "texture (uploaded from the pixel buffer) vs CUDA-only image: %d pixels differ\n",
            textureDifferences);
        failures += textureDifferences != 0;
        const GLenum error = glGetError();
        if (error != GL_NO_ERROR) {
            std::printf("GL error 0x%x\n", error);
            ++failures;
        }

        // Cost of the interop frame (map, render, unmap) against the CUDA-only render + download.
        glBindBuffer(GL_PIXEL_UNPACK_BUFFER, pbo);
        const auto t0 = std::chrono::steady_clock::now();
        for (int i = 0; i < 10; ++i) {
            frame = cuda.renderDeviceImage(scene, width, height, stats);
            cuda.copyToPixelBuffer(*frame, *target);
        }
        glFinish();
        const auto t1 = std::chrono::steady_clock::now();
        for (int i = 0; i < 10; ++i) cuda.renderRgba8(scene, width, height, reference);
        const auto t2 = std::chrono::steady_clock::now();
        std::printf(
            "%dx%d DO frame: device frame + copy into GL %.2f ms, CUDA render + copy to "
            "host %.2f ms\n",
            width, height, std::chrono::duration<double, std::milli>(t1 - t0).count() / 10,
            std::chrono::duration<double, std::milli>(t2 - t1).count() / 10);
    } catch (const RenderError& e) {
        std::printf("interop failed: %s\n", e.what());
        return 1;
    }
    std::printf(failures == 0 ? "interop: PASS\n" : "interop: FAIL\n");
    return failures == 0 ? 0 : 1;
}
