#pragma once

#include <QCommandLineOption>
#include <QCommandLineParser>
#include <QList>

#include "penumbra/store/Hdf5Store.h"

namespace penumbra::cli {

// The volume output options that import, convert and synth share: --format pvol|hdf5 (import
// also auto, its default; float32|uint8 is the older spelling of --type), --type (withType),
// --compression and --brick-size (HDF5 only). volumeOutput() checks them before any work.
struct VolumeOutput {
    bool store = false;      // the HDF5 store rather than a .pvol
    bool automatic = false;  // --format auto: chosen by the cube's size (resolveVolumeFormat)
    VoxelType type = VoxelType::Float32;
    StoreWriteOptions storeOptions;
};
QList<QCommandLineOption> volumeOutputOptions(bool withType, const QString& defaultFormat);
VolumeOutput volumeOutput(const QCommandLineParser& parser, bool withType,
                          bool automaticAllowed = false);

}  // namespace penumbra::cli
