#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>
#include "penumbra/render/Export.h"

#include <glm/glm.hpp>

#include "penumbra/render/BrickedVolume.h"
#include "penumbra/render/Camera.h"

namespace penumbra::render {

enum class VoxelFormat { UInt8, Float32 };

// A view of the voxels the renderer samples: not owned. Axis 0 varies fastest in memory.
// voxelToWorld places voxel centres in world space (object space of the ray caster).
struct PENUMBRA_RENDER_EXPORT VolumeView {
    const void* voxels = nullptr;
    VoxelFormat format = VoxelFormat::UInt8;
    glm::ivec3 dims{0, 0, 0};
    glm::mat4 voxelToWorld{1.0f};
    // Bump when the voxels behind `voxels` change, so that a backend holding a copy (the CUDA
    // array, the CPU's coarse level) makes it again. The application sets it to the storage's
    // identity (VoxelStorage::identity), unique to each volume it opens: a volume opened later
    // may be mapped at the address of one closed before.
    uint64_t revision = 0;

    std::size_t voxelCount() const {
        return static_cast<std::size_t>(dims.x) * static_cast<std::size_t>(dims.y) *
               static_cast<std::size_t>(dims.z);
    }
    std::size_t byteSize() const { return voxelCount() * (format == VoxelFormat::UInt8 ? 1 : 4); }
};

// Voxel → world for a volume of `dims`, centred on the origin, with `spacing` world units
// between voxel centres along each storage axis, and the axes permuted/flipped by `axes`
// (columns: the world direction of storage axes 0, 1, 2).
PENUMBRA_RENDER_EXPORT glm::mat4 centredVoxelToWorld(glm::ivec3 dims, glm::vec3 spacing,
                                                     glm::mat3 axes = glm::mat3(1.0f));

// The transfer function as the renderer consumes it: `entries` RGBA values (colour not
// premultiplied, alpha in [0, 1]) interpolated linearly. For uint8 volumes there are 256 entries,
// one per code. For float32 volumes the value range [valueMin, valueMax] maps onto the entries at
// float precision (no 8-bit quantisation of the data).
struct PENUMBRA_RENDER_EXPORT TransferTable {
    std::vector<std::array<float, 4>> entries;
    float valueMin = 0.0f;  // float32 volumes only
    float valueMax = 1.0f;
};

enum class Shading { EmissionAbsorption, DirectionalOcclusion };
PENUMBRA_RENDER_EXPORT const char* toString(Shading shading);

// Interactive: half resolution, twice the step and twice the occlusion interval (so the cone
// footprint per unit depth, tan θ, is unchanged). Final: as set.
enum class Quality { Interactive, Final };

// What a scene may hold: three slice planes and four horizon surfaces.
inline constexpr int kMaxSlicePlanes = 3;
inline constexpr int kMaxSurfaces = 4;

struct PENUMBRA_RENDER_EXPORT RenderParams {
    Shading shading = Shading::DirectionalOcclusion;
    float step = 1.0f;           // Δt, world units (1 = one voxel of unit spacing)
    float referenceStep = 1.0f;  // Δt₀ of the opacity correction α' = 1 − (1 − α)^(Δt/Δt₀)
    int occlusionInterval = 1;       // Δb, samples between occlusion-buffer updates
    float coneAngleDegrees = 30.0f;  // θ of the cone phase function
    float absorption = 1.0f;         // scales the transfer function's opacity
    float ambient = 1.0f;            // L_ambient
    // How much of a horizon surface shows through the volume in front of it, in [0, 1]: its
    // pixels are (1 − r) · (volume over surface) + r · (surface lit by L_ambient alone). 0: the
    // plain composite. A display aid for interpretation, not part of the light transport.
    float surfaceReveal = 0.0f;
    bool earlyTermination = true;  // stop compositing at accumulated α ≥ 0.99
    // The direction towards the light in eye space (the camera looks along −z): (0, 0, 1) is the
    // headlight of the seed, any length. The occlusion cone's axis is tilted to it
    // (docs/renderer.md, "Light direction"); a direction the cone cannot take (behind the volume,
    // or tilted so far that the cone would reach the slices' plane) is replaced by the nearest
    // allowed one (effectiveLight). Not finite or zero: the frame is refused.
    glm::vec3 light{0.0f, 0.0f, 1.0f};
    Quality quality = Quality::Final;
    glm::vec3 background{0.0f, 0.0f, 0.0f};

    // The parameters actually used at a quality level, and the image scale (1 or 1/2).
    RenderParams atQuality(Quality q) const;
    float resolutionScale() const { return quality == Quality::Interactive ? 0.5f : 1.0f; }
};

// The light direction a frame uses for a requested one: the unit vector itself where the cone
// (half-angle θ) tilted to it stays in front of the slices, i.e. its tilt from the view axis is
// at most kMaxLightTilt(θ) = max(0°, 85° − θ); otherwise the allowed direction nearest to it, of
// the same azimuth about the view axis at that greatest tilt (straight behind the viewer's axis:
// tilted towards screen up). Throws RenderError where `light` is not finite or is zero.
struct PENUMBRA_RENDER_EXPORT EffectiveLight {
    glm::vec3 direction{0.0f, 0.0f, 1.0f};  // unit, eye space
    float tiltDegrees = 0.0f;               // the angle between direction and the view axis +z
    float requestedTiltDegrees = 0.0f;      // the same of the light asked for (up to 180°)
    bool limited = false;                   // direction is not the one asked for
    bool headlight() const { return direction.x == 0.0f && direction.y == 0.0f; }
};
PENUMBRA_RENDER_EXPORT float maxLightTiltDegrees(float coneAngleDegrees);
PENUMBRA_RENDER_EXPORT EffectiveLight effectiveLight(const glm::vec3& light,
                                                     float coneAngleDegrees);

// An opaque plane through the volume, perpendicular to a storage axis (0, 1, 2) at a voxel
// coordinate: the current inline, crossline and time slice of the 3D view. Rays stop at the
// first plane they meet; it shows the volume's value there through the transfer function's
// colour, shaded by the occlusion like any sample, and occludes what lies behind it.
struct PENUMBRA_RENDER_EXPORT SlicePlane {
    int axis = 0;
    float position = 0.0f;
};

// An arbitrary line's curtain: opaque vertical walls through the volume, each the segment from
// (y0, z0) to (y1, z1) in voxel coordinates of storage axes 1 and 2 (crossline and inline) over
// all of axis 0 (the samples). Rays stop at the first wall they meet, as at a slice plane, and it
// shows the volume's value there in the planes' colours.
inline constexpr int kMaxCurtainWalls = 32;
struct PENUMBRA_RENDER_EXPORT CurtainWall {
    float y0 = 0.0f, z0 = 0.0f, y1 = 0.0f, z1 = 0.0f;
};

// An opaque interpreted surface (a horizon) as a height field over the volume's storage axes 1
// and 2: cell (u, v) = (axis-1 index, axis-2 index) at heights[v · dims.y + u] holds the surface's
// voxel coordinate along axis 0 (NaN: no surface there), and colours[3 · (v · dims.y + u)] its RGB.
// Between cell centres the height is bilinear; cells with an undefined corner are holes. Rays stop
// at the first surface they meet, like at a slice plane: it is composited with V like any sample
// (so the volume in front shades it) and occludes what lies behind it. Not owned.
struct PENUMBRA_RENDER_EXPORT HeightFieldSurface {
    const float* heights = nullptr;
    const uint8_t* colours = nullptr;
    float minHeight = 0.0f, maxHeight = 0.0f;  // range of the defined heights
    uint64_t revision = 0;  // bump when the data behind the pointers changes (device copies)
};

struct PENUMBRA_RENDER_EXPORT Scene {
    // The volume's format, dims, placement and identity. Its voxels are either in memory
    // (volume.voxels) or streamed: then volume.voxels is null and `bricks` holds what is resident
    // (levels[0].dims == volume.dims); only the CPU backend samples bricks.
    VolumeView volume;
    std::shared_ptr<const BrickedVolume> bricks;
    std::vector<SlicePlane> planes;    // at most 3
    std::vector<CurtainWall> curtain;  // at most kMaxCurtainWalls
    // The slice planes' colours on the transfer table's value axis (as many entries as
    // transfer.entries), so that the 3D planes can use the 2D views' colour map and clip; empty:
    // the planes show the transfer function's colour.
    std::vector<std::array<float, 3>> planeColours;
    std::vector<HeightFieldSurface> surfaces;  // at most 4
    TransferTable transfer;
    Camera camera;
    RenderParams params;
    // Owners of data the views above point to, so that a copy of the scene (a frame rendering in
    // the background) keeps them alive while the caller moves on.
    std::vector<std::shared_ptr<const void>> keepAlive;
};

}  // namespace penumbra::render
