#pragma once

#include "penumbra/data/Export.h"

// The bridge from the interpretation model (modules) to the renderer (renderer/): a volume view
// placed in the 3D view's world, and the transfer table for a volume's voxel type.
#include <array>
#include <cstdint>

#include "penumbra/render/Scene.h"
#include "penumbra/seismic/Dataset.h"
#include "penumbra/tf/Colormaps.h"
#include "penumbra/tf/TransferFunction.h"

namespace penumbra {

// World placement of a survey volume: samples run down (−Y), crosslines along +X, inlines along
// −Z (so that a top view shows crosslines to the right and inlines upward, like the base map of
// a survey whose inlines run north). One world unit per trace; `verticalScale` world units per
// sample.
PENUMBRA_DATA_EXPORT glm::mat4 surveyVoxelToWorld(const VolumeShape& shape,
                                                  float verticalScale = 1.0f);

PENUMBRA_DATA_EXPORT render::VolumeView volumeView(const Volume& volume,
                                                   float verticalScale = 1.0f);

// uint8: the 256 entries are the TF at each code's amplitude; float32: 1024 entries across the
// TF's value range (interpolated at float precision by the renderer).
PENUMBRA_DATA_EXPORT render::TransferTable transferTable(const TransferFunction& tf,
                                                         const Volume& volume);
// The same for voxels of `type` and `mapping` that are not in memory (a streamed store).
PENUMBRA_DATA_EXPORT render::TransferTable transferTable(const TransferFunction& tf, VoxelType type,
                                                         const ValueMapping& mapping);

// The 3D slice planes' colours on `table`'s value axis (Scene::planeColours): the 2D views'
// colour map from −clip to +clip (reversed: +clip to −clip), so that a plane in the 3D view looks
// like the same slice in its 2D view.
PENUMBRA_DATA_EXPORT std::vector<std::array<float, 3>> planeColourTable(
    const render::TransferTable& table, const Volume& volume, SeismicColormap map, double clip,
    bool reversed);
PENUMBRA_DATA_EXPORT std::vector<std::array<float, 3>> planeColourTable(
    const render::TransferTable& table, VoxelType type, const ValueMapping& mapping,
    SeismicColormap map, double clip, bool reversed);

// The default 3D Z scale (world units per sample; one per trace across): 1, or less for a survey
// with more samples than traces along its longer side, so that its box is no taller than wide.
PENUMBRA_DATA_EXPORT double defaultVerticalScale(const VolumeShape& shape);

// The TF a survey opens with: red-white-blue, near-zero amplitudes hidden, clipped at the 0.5 %
// percentiles.
PENUMBRA_DATA_EXPORT TransferFunction defaultTransferFunction(const VolumeStatistics& stats);
// The default for a dataset: as above for seismic amplitudes; for a semblance attribute dataset
// (its attribute.json, docs/attributes.md) "coherence", grey from black (0) to white (1) with the
// discontinuities opaque and the coherent rest clear, as coherence volumes are shown in 3D.
PENUMBRA_DATA_EXPORT TransferFunction defaultTransferFunction(const Dataset& dataset);
PENUMBRA_DATA_EXPORT double symmetricClip(const VolumeStatistics& stats, double percentile = 0.5);

// A camera that frames the whole volume from (azimuth, elevation), `distanceFactor` times the
// framing distance.
// The colour of a relative depth t ∈ [0, 1] on horizon maps and surfaces (Turbo, shallow red,
// deep blue).
PENUMBRA_DATA_EXPORT std::array<uint8_t, 3> depthColour(double t);

PENUMBRA_DATA_EXPORT render::Camera framingCamera(const render::VolumeView& view, float azimuth,
                                                  float elevation, float distanceFactor = 1.0f);
// The same framing from the direction, field of view and projection of `like` (the view kept as
// the box changes shape, e.g. with the vertical scale).
PENUMBRA_DATA_EXPORT render::Camera framingCamera(const render::VolumeView& view,
                                                  const render::Camera& like);

}  // namespace penumbra
