// CPU renderer benchmark (label bench): samples per second and ms per frame at 512² and 1024², on
// 256³ and 512³ synthetic volumes in uint8 and float32, for EA and DO with Δb ∈ {1, 2, 4} (and DO
// Δb = 1 with the occlusion taps read one by one instead of as a 3×3 stencil, and DO Δb = 1 and 4
// under a light tilted 35° from the view, issue "Light from any direction"); with,
// side by side in the same run, VTK's vtkFixedPointVolumeRayCastMapper (multi-threaded CPU
// ray casting, no occlusion) rendering the same volume offscreen at the same size, sample
// distance, transfer function and opacity unit distance, on the same number of threads, its
// renders alternating with those of DO Δb = 1. Each figure is the median of --repeats renders.
//
//   bench_render [--threads N] [--sizes 512,1024] [--volumes 256,512] [--repeats N] [--quick]
//
// Prints a Markdown table (for docs/performance.md).
#include <vtkCamera.h>
#include <vtkColorTransferFunction.h>
#include <vtkFixedPointVolumeRayCastMapper.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkMultiThreader.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "penumbra/render/CpuRenderer.h"
#include "penumbra/scene/RenderScene.h"
#include "penumbra/synthetic/Synthetic.h"
#include "penumbra/volume/Statistics.h"

using namespace penumbra;

namespace {

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

struct Options {
    int threads = 2;
    std::vector<int> sizes{512, 1024};
    std::vector<int> volumes{256, 512};
    int repeats = 3;
};

std::vector<int> parseList(const char* text) {
    std::vector<int> out;
    for (const char* p = text; *p;) {
        out.push_back(std::atoi(p));
        while (*p && *p != ',') ++p;
        if (*p == ',') ++p;
    }
    return out;
}

// VTK: the same volume, TF, camera and sample distance. renderMilliseconds() times one Render()
// of the window (ray casting on `threads` threads plus drawing the image).
class VtkPeer {
  public:
    VtkPeer(const Volume& volume, const TransferFunction& tf, const render::Scene& scene, int size,
            int threads) {
        const VolumeShape s = volume.shape();
        // VTK's x varies fastest: samples, then crosslines, then inlines, as in Penumbra's
        // storage.
        image_->SetDimensions(static_cast<int>(s.samples), static_cast<int>(s.crosslines),
                              static_cast<int>(s.inlines));
        image_->SetSpacing(1, 1, 1);
        image_->SetOrigin(0, 0, 0);
        const vtkIdType n = static_cast<vtkIdType>(s.voxelCount());
        if (volume.type() == VoxelType::UInt8) {
            vtkNew<vtkUnsignedCharArray> scalars;
            scalars->SetArray(const_cast<uint8_t*>(volume.u8()), n, 1);
            image_->GetPointData()->SetScalars(scalars);
        } else {
            vtkNew<vtkFloatArray> scalars;
            scalars->SetArray(const_cast<float*>(volume.f32()), n, 1);
            image_->GetPointData()->SetScalars(scalars);
        }
        // Transfer function in the scalars' own units: codes for uint8, amplitudes for float32.
        const int entries = 256;
        for (int i = 0; i < entries; ++i) {
            const double scalar =
                volume.type() == VoxelType::UInt8
                    ? i
                    : tf.valueMin + (tf.valueMax - tf.valueMin) * i / (entries - 1);
            const double amplitude = volume.type() == VoxelType::UInt8
                                         ? volume.mapping().offset + volume.mapping().scale * i
                                         : scalar;
            const Rgba c = tf.evaluate(amplitude);
            colour_->AddRGBPoint(scalar, c[0], c[1], c[2]);
            opacity_->AddPoint(scalar, c[3]);
        }
        property_->SetColor(colour_);
        property_->SetScalarOpacity(opacity_);
        property_->SetInterpolationTypeToLinear();
        property_->ShadeOff();
        property_->SetScalarOpacityUnitDistance(scene.params.referenceStep);  // same α correction
        mapper_->SetInputData(image_);
        mapper_->SetNumberOfThreads(threads);
        mapper_->SetSampleDistance(scene.params.step);
        mapper_->SetInteractiveSampleDistance(scene.params.step);
        mapper_->AutoAdjustSampleDistancesOff();
        mapper_->SetImageSampleDistance(1.0);
        mapper_->SetMinimumImageSampleDistance(1.0);
        mapper_->SetMaximumImageSampleDistance(1.0);
        mapper_->LockSampleDistanceToInputSpacingOff();
        actor_->SetMapper(mapper_);
        actor_->SetProperty(property_);
        // Place VTK's volume where Penumbra's is: apply the same voxel → world matrix.
        for (int r = 0; r < 4; ++r)
            for (int c = 0; c < 4; ++c) matrix_->SetElement(r, c, scene.volume.voxelToWorld[c][r]);
        actor_->SetUserMatrix(matrix_);
        renderer_->AddVolume(actor_);
        renderer_->SetBackground(0, 0, 0);
        window_->SetOffScreenRendering(1);
        window_->SetSize(size, size);
        window_->AddRenderer(renderer_);
        vtkCamera* camera = renderer_->GetActiveCamera();
        const glm::vec3 eye = scene.camera.eye(), target = scene.camera.target,
                        up = scene.camera.up();
        camera->SetPosition(eye.x, eye.y, eye.z);
        camera->SetFocalPoint(target.x, target.y, target.z);
        camera->SetViewUp(up.x, up.y, up.z);
        camera->SetViewAngle(scene.camera.fieldOfViewDegrees);
        camera->SetClippingRange(scene.camera.nearPlane, scene.camera.farPlane);
        window_->Render();  // warm-up: builds the min/max volume for space leaping
    }

    double renderMilliseconds() {
        renderer_->GetActiveCamera()->Modified();
        const auto t0 = std::chrono::steady_clock::now();
        window_->Render();
        return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
            .count();
    }

  private:
    vtkNew<vtkImageData> image_;
    vtkNew<vtkColorTransferFunction> colour_;
    vtkNew<vtkPiecewiseFunction> opacity_;
    vtkNew<vtkVolumeProperty> property_;
    vtkNew<vtkFixedPointVolumeRayCastMapper> mapper_;
    vtkNew<vtkVolume> actor_;
    vtkNew<vtkMatrix4x4> matrix_;
    vtkNew<vtkRenderer> renderer_;
    vtkNew<vtkRenderWindow> window_;
};

}  // namespace

int main(int argc, char** argv) {
    Options options;
    for (int i = 1; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--threads") && i + 1 < argc)
            options.threads = std::atoi(argv[++i]);
        else if (!std::strcmp(argv[i], "--sizes") && i + 1 < argc)
            options.sizes = parseList(argv[++i]);
        else if (!std::strcmp(argv[i], "--volumes") && i + 1 < argc)
            options.volumes = parseList(argv[++i]);
        else if (!std::strcmp(argv[i], "--repeats") && i + 1 < argc)
            options.repeats = std::atoi(argv[++i]);
        else if (!std::strcmp(argv[i], "--quick"))
            options.sizes = {256}, options.volumes = {128}, options.repeats = 1;
    }
    vtkMultiThreader::SetGlobalMaximumNumberOfThreads(options.threads);
    std::printf(
        "| volume | format | image | Penumbra EA ms | DO Δb=1 ms | DO Δb=2 ms | DO Δb=4 ms | DO "
        "Δb=1, 8 taps ms | DO Δb=1 Msamples/s | VTK EA ms | VTK EA / Penumbra DO Δb=1 | tilted "
        "light Δb=1 ms | tilted Δb=4 ms | tilted / headlight Δb=1 | Δb=4 |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    render::CpuRenderer cpu(options.threads);
    for (int edge : options.volumes) {
        SyntheticSpec spec;
        spec.shape = {edge, edge, edge};
        spec.seed = 1;
        SyntheticModel model(spec);
        Volume f32 = Volume::allocate(spec.shape, VoxelType::Float32);
        model.fill(f32);
        const VolumeStatistics stats = computeStatistics(f32);
        const Volume u8 = quantizeToUInt8(f32, stats, QuantizeOptions{});
        for (const Volume* volume :
             {static_cast<const Volume*>(&u8), static_cast<const Volume*>(&f32)}) {
            const TransferFunction tf = defaultTransferFunction(stats);
            render::Scene scene;
            scene.volume = volumeView(*volume);
            scene.transfer = transferTable(tf, *volume);
            scene.camera = framingCamera(scene.volume, 35.0f, 25.0f);
            scene.params.step = 1.0f;
            for (int size : options.sizes) {
                render::Image image;
                image.resize(size, size);
                auto time = [&](render::Shading shading, int interval, uint64_t* samples) {
                    scene.params.shading = shading;
                    scene.params.occlusionInterval = interval;
                    std::vector<double> ms;
                    render::RenderStats st;
                    for (int r = 0; r < options.repeats; ++r) {
                        st = cpu.render(scene, image);
                        ms.push_back(st.milliseconds);
                    }
                    if (samples) *samples = st.samples;
                    return median(ms);
                };
                const double ea = time(render::Shading::EmissionAbsorption, 1, nullptr);
                // DO Δb = 1 and VTK, the pair the goal compares, in alternating renders, so that
                // the VM's speed drifting over the minutes of a case moves both alike.
                VtkPeer vtkPeer(*volume, tf, scene, size, options.threads);
                scene.params.shading = render::Shading::DirectionalOcclusion;
                scene.params.occlusionInterval = 1;
                std::vector<double> do1Ms, vtkMs;
                uint64_t samples = 0;
                for (int r = 0; r < options.repeats; ++r) {
                    const render::RenderStats st = cpu.render(scene, image);
                    do1Ms.push_back(st.milliseconds);
                    samples = st.samples;
                    vtkMs.push_back(vtkPeer.renderMilliseconds());
                }
                const double do1 = median(do1Ms), vtk = median(vtkMs);
                const double do2 = time(render::Shading::DirectionalOcclusion, 2, nullptr);
                const double do4 = time(render::Shading::DirectionalOcclusion, 4, nullptr);
                // The peer of the 3×3 occlusion stencil: the 8 bilinear taps it replaces.
                cpu.setOcclusionStencil(false);
                const double do1Taps = time(render::Shading::DirectionalOcclusion, 1, nullptr);
                cpu.setOcclusionStencil(true);
                // A light from the upper left, 35° off the view axis (its 8 taps on the ellipse).
                scene.params.light = glm::vec3(-0.4056f, 0.4056f, 0.8192f);
                const double tilted1 = time(render::Shading::DirectionalOcclusion, 1, nullptr);
                const double tilted4 = time(render::Shading::DirectionalOcclusion, 4, nullptr);
                scene.params.light = glm::vec3(0.0f, 0.0f, 1.0f);
                std::printf(
                    "| %d³ | %s | %d² | %.0f | %.0f | %.0f | %.0f | %.0f | %.1f | %.0f | %.2f | "
                    "%.0f | %.0f | %.2f | %.2f |\n",
                    edge, toString(volume->type()), size, ea, do1, do2, do4, do1Taps,
                    samples / do1 / 1e3, vtk, vtk / do1, tilted1, tilted4, tilted1 / do1,
                    tilted4 / do4);
                std::fflush(stdout);
            }
        }
    }
    return 0;
}
