#pragma once

#include "penumbra/data/Export.h"

#include <filesystem>
#include <string>

#include "penumbra/core/Error.h"
#include "penumbra/core/StagedFolder.h"
#include "penumbra/store/VolumeStore.h"
#include "penumbra/survey/Survey.h"
#include "penumbra/volume/VolumeFile.h"

namespace penumbra {

// A dataset folder is what `penumbra import` and `penumbra synth` write: the survey definition
// (survey.json) beside the native volume (volume.pvol), plus any horizon files, and last the
// manifest (dataset.json) that lists every file with its size. A folder without a complete
// manifest is never opened as a dataset.
inline constexpr const char* kSurveyFileName = "survey.json";
inline constexpr const char* kVolumeFileName = "volume.pvol";
inline constexpr const char* kStoreFileName = "volume.h5";  // the HDF5 store, in place of the .pvol
inline constexpr const char* kXdmfFileName = "volume.xdmf";  // the store's sidecar for ParaView
inline constexpr const char* kDatasetManifestName = "dataset.json";
// What an attribute dataset was computed from (penumbra/attributes/Attributes.h).
inline constexpr const char* kAttributeFileName = "attribute.json";

struct PENUMBRA_DATA_EXPORT Dataset {
    std::filesystem::path folder;
    std::filesystem::path volumePath;
    Survey survey;
    Volume volume;
    VolumeFileInfo info;  // shape, type, mapping and statistics from the header
    // The HDF5 store the volume came from (null for a .pvol). Its level 0 is read into `volume`
    // when the dataset opens (unless opened for streaming); the coarser levels stay on disk.
    std::shared_ptr<const VolumeStore> store;
};

// Opens a dataset folder, a .pvol file or an HDF5 store (.h5). A volume file inside a dataset
// folder (one with a manifest or a survey.json) opens that dataset; a lone .pvol gets a survey of
// unit bins numbered from 1, a lone store the survey its attributes hold. A folder holds
// volume.pvol or volume.h5.
// Checks that survey and volume agree, and first removes what interrupted writes of this
// folder left behind. Throws penumbra::Error naming the file and the problem.
// With StoreAccess::Streamed a store's level 0 is not read: `volume` stays empty and the caller
// reads bricks from `store` (the streaming renderer, StreamedVolume.h); `info` still describes it.
// StoreAccess::Automatic reads it into memory where it takes at most half of the machine's
// memory (kInMemoryShare), and streams it otherwise (the workspace's choice). A .pvol is always
// memory-mapped.
enum class StoreAccess { InMemory, Streamed, Automatic };
inline constexpr double kInMemoryShare = 0.5;
PENUMBRA_DATA_EXPORT double physicalMemoryBytes();  // what the share is of
PENUMBRA_DATA_EXPORT Dataset openDataset(const std::filesystem::path& folderOrVolume,
                                         StoreAccess access = StoreAccess::InMemory);
// Whether a dataset's volume is read brick by brick from its store (opened Streamed, or
// Automatic and too large for memory).
inline bool isStreamed(const Dataset& dataset) {
    return dataset.store && dataset.volume.empty();
}

// A survey for a volume that has no definition of its own: lines numbered from 1, unit bins,
// 4 ms samples, no CRS.
PENUMBRA_DATA_EXPORT Survey defaultSurveyFor(const VolumeShape& shape);

// What to do when the output folder of a write already holds a dataset.
enum class ExistingDataset { Refuse, Replace };

// The output folder holds a dataset and replacing it was not asked for.
class PENUMBRA_DATA_EXPORT DatasetExistsError : public Error {
  public:
    using Error::Error;
};

// Checks an output folder before any work: it may be new, empty, or hold a dataset (replaced
// only with ExistingDataset::Replace). A folder holding anything else is refused, since replacing
// it would delete those files. Throws DatasetExistsError or penumbra::Error naming the folder.
PENUMBRA_DATA_EXPORT void checkDatasetTarget(const std::filesystem::path& target,
                                             ExistingDataset existing);

// Writes a dataset folder as a whole or not at all: the files go into a hidden sibling folder
// (folder()), and commit() writes the manifest there, then swaps the folder in for the target
// in one rename (StagedFolder). Destroying the writer before commit() removes everything it
// wrote; the old dataset, if any, is untouched until the swap and complete after it.
class PENUMBRA_DATA_EXPORT DatasetWriter {
  public:
    DatasetWriter(const std::filesystem::path& target, ExistingDataset existing);

    const std::filesystem::path& folder() const { return staging_.path(); }
    const std::filesystem::path& target() const { return staging_.target(); }
    std::filesystem::path volumePath() const { return folder() / kVolumeFileName; }
    std::filesystem::path storePath() const { return folder() / kStoreFileName; }
    std::filesystem::path surveyPath() const { return folder() / kSurveyFileName; }

    // `writtenBy` names the command, for the record ("penumbra import f3.sgy").
    void commit(const std::string& writtenBy, const StagedFolder::Observer& observer = {});

    // Runs `write` (which fills folder() and commits), reporting any error about a file in it
    // as the user knows that file: under the target folder, not the hidden staging folder.
    template <typename Write>
    void write(Write&& write) {
        try {
            write();
        } catch (const Cancelled&) {
            throw;
        } catch (const Error& e) {
            throw errorForTarget(e);
        }
    }
    Error errorForTarget(const Error& error) const;

  private:
    StagedFolder staging_;
};

}  // namespace penumbra
