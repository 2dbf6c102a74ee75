#include "penumbra/seismic/Dataset.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <new>

#include <nlohmann/json.hpp>

#include "penumbra/core/AtomicFile.h"
#include "penumbra/core/Error.h"
#include "penumbra/core/FileChecks.h"
#include "penumbra/store/Hdf5Store.h"
#include "penumbra/survey/SurveyJson.h"

namespace penumbra {
namespace fs = std::filesystem;

namespace {

constexpr const char* kManifestFormat = "penumbra-dataset";
constexpr int kManifestVersion = 1;

// The files a dataset folder may hold: those Penumbra writes into it, and the hidden temporary
// files of interrupted writes. Anything else belongs to the user.
bool isDatasetFile(const std::string& name) {
    if (name == kVolumeFileName || name == kStoreFileName || name == kXdmfFileName ||
        name == kSurveyFileName || name == kDatasetManifestName || name == "synthetic.json" ||
        name == kAttributeFileName)
        return true;
    if (name.rfind("horizon_", 0) == 0 && name.size() > 12 &&
        name.compare(name.size() - 4, 4, ".txt") == 0)
        return true;
    return name.size() > 1 && name[0] == '.' &&
           (name.find(".tmp-") != std::string::npos || name.find(".partial-") != std::string::npos);
}

// Checks the manifest of a dataset folder: present, readable, and every file it lists present
// with the size it lists.
void checkManifest(const fs::path& folder) {
    const fs::path manifest = folder / kDatasetManifestName;
    if (notARegularFile(manifest))
        throw Error(folder.string(),
                    std::string("not a complete Penumbra dataset: no ") + kDatasetManifestName +
                        " (the write that made it was interrupted, or it predates dataset "
                        "manifests); import or generate it again");
    const std::string text = readTextDocument(manifest, std::size_t(16) << 20);
    const auto j = nlohmann::json::parse(text, nullptr, false);
    if (j.is_discarded() || !j.is_object() || j.value("format", "") != kManifestFormat ||
        !j.contains("files") || !j["files"].is_array())
        throw Error(manifest.string(), "not a Penumbra dataset manifest");
    if (!j.contains("version") || !j["version"].is_number_integer() ||
        j["version"].get<int64_t>() > kManifestVersion)
        throw Error(manifest.string(), "unsupported dataset manifest version");
    bool hasVolume = false, hasSurvey = false;
    for (const auto& f : j["files"]) {
        if (!f.is_object() || !f.contains("name") || !f["name"].is_string() ||
            !f.contains("bytes") || !f["bytes"].is_number_unsigned())
            throw Error(manifest.string(), "damaged file list");
        const std::string name = f["name"].get<std::string>();
        if (name.empty() || name.find('/') != std::string::npos || name == "." || name == "..")
            throw Error(manifest.string(), "damaged file list");
        const fs::path file = folder / name;
        if (const auto problem = notARegularFile(file)) throw Error(file.string(), *problem);
        std::error_code ec;
        const auto bytes = fs::file_size(file, ec);
        if (ec || bytes != f["bytes"].get<uint64_t>())
            throw Error(file.string(), "has " + std::to_string(ec ? 0 : bytes) +
                                           " bytes where the dataset manifest lists " +
                                           std::to_string(f["bytes"].get<uint64_t>()) +
                                           ": the dataset was changed or damaged");
        hasVolume |= name == kVolumeFileName || name == kStoreFileName;
        hasSurvey |= name == kSurveyFileName;
    }
    if (!hasVolume || !hasSurvey)
        throw Error(manifest.string(),
                    std::string("lists no ") +
                        (hasVolume ? kSurveyFileName : "volume (volume.pvol or volume.h5)"));
}

std::string gigabytes(double bytes) {
    char text[32];
    std::snprintf(text, sizeof text, "%.1f GB", bytes / 1e9);
    return text;
}

// A store's level 0, read into memory (until the renderers stream bricks): refused with the
// sizes when it cannot fit, rather than failing inside the read or being killed for memory.
Volume readLevelZero(const VolumeStore& store) {
    const StoreLayout& layout = store.layout();
    const double bytes = double(layout.shape().voxelCount()) * double(voxelBytes(layout.type));
    const double memory = physicalMemoryBytes();
    const std::string why =
        " to open it: the workspace reads a store's full resolution into memory (penumbra "
        "render --stream renders it brick by brick, docs/formats.md)";
    if (bytes > memory)
        throw Error(store.path().string(), "its full resolution is " + gigabytes(bytes) +
                                               ", more than this machine's " + gigabytes(memory) +
                                               " of memory" + why);
    try {
        return store.readLevel(0);
    } catch (const std::bad_alloc&) {
        throw Error(store.path().string(), "not enough free memory for its full resolution (" +
                                               gigabytes(bytes) + ")" + why);
    }
}

}  // namespace

double physicalMemoryBytes() {
    return double(::sysconf(_SC_PHYS_PAGES)) * double(::sysconf(_SC_PAGE_SIZE));
}

Survey defaultSurveyFor(const VolumeShape& shape) {
    Survey s;
    s.name = "volume";
    s.inlines = {1, static_cast<int>(shape.inlines), 1};
    s.crosslines = {1, static_cast<int>(shape.crosslines), 1};
    s.z = {ZDomain::Time, ZUnit::Milliseconds, 0.0, 4.0, static_cast<int>(shape.samples)};
    s.transform = {0.0, 0.0, 1.0, 0.0, 1.0, 0.0};
    return s;
}

Dataset openDataset(const fs::path& folderOrVolume, StoreAccess access) {
    Dataset d;
    std::error_code ec;
    // Interrupted writes may have left a folder aside (put back) or staging folders (removed).
    cleanUpStagedFolders(folderOrVolume);
    const bool isVolumeFile = folderOrVolume.extension() == kVolumeFileExtension ||
                              folderOrVolume.extension() == kStoreFileExtension;
    if (isVolumeFile) cleanUpStagedFolders(folderOrVolume.parent_path());
    if (!fs::exists(folderOrVolume, ec)) throw Error(folderOrVolume.string(), "file not found");
    const bool isFolder = fs::is_directory(folderOrVolume, ec);
    d.folder = isFolder ? folderOrVolume : folderOrVolume.parent_path();
    if (d.folder.empty()) d.folder = ".";
    // A folder's volume is its volume.pvol, or its store where it has one instead.
    d.volumePath = !isFolder ? folderOrVolume
                   : notARegularFile(folderOrVolume / kVolumeFileName) &&
                           !notARegularFile(folderOrVolume / kStoreFileName)
                       ? folderOrVolume / kStoreFileName
                       : folderOrVolume / kVolumeFileName;
    // A volume beside a survey definition belongs to a dataset, which must then be complete.
    const bool inDataset = isFolder || !notARegularFile(d.folder / kDatasetManifestName) ||
                           !notARegularFile(d.folder / kSurveyFileName);
    if (inDataset) {
        removeStaleTemporaryFiles(d.folder);
        if (isFolder && notARegularFile(d.folder / kDatasetManifestName) &&
            notARegularFile(d.volumePath) && notARegularFile(d.folder / kSurveyFileName))
            throw Error(d.folder.string(),
                        std::string("not a Penumbra dataset folder: no ") + kVolumeFileName);
        checkManifest(d.folder);
    }
    if (d.volumePath.extension() == kStoreFileExtension) {
        d.store = openHdf5Store(d.volumePath);
        const StoreLayout& layout = d.store->layout();
        if (access == StoreAccess::Automatic) {
            const double bytes =
                double(layout.shape().voxelCount()) * double(voxelBytes(layout.type));
            access = bytes <= kInMemoryShare * physicalMemoryBytes() ? StoreAccess::InMemory
                                                                     : StoreAccess::Streamed;
        }
        if (access == StoreAccess::InMemory) d.volume = readLevelZero(*d.store);
        d.info = {layout.shape(), layout.type, layout.mapping, d.store->statistics(), 0};
    } else {
        d.volume = openVolume(d.volumePath, &d.info);
    }
    const auto surveyPath = d.folder / kSurveyFileName;
    if (inDataset) {
        d.survey = loadSurvey(surveyPath);
        const VolumeShape shape = d.info.shape;
        if (d.survey.inlines.count() != shape.inlines ||
            d.survey.crosslines.count() != shape.crosslines || d.survey.z.count != shape.samples)
            throw Error(surveyPath.string(),
                        "survey geometry (" + std::to_string(d.survey.inlines.count()) + " × " +
                            std::to_string(d.survey.crosslines.count()) + " × " +
                            std::to_string(d.survey.z.count) + ") does not match the volume (" +
                            std::to_string(shape.inlines) + " × " +
                            std::to_string(shape.crosslines) + " × " +
                            std::to_string(shape.samples) + ")");
    } else if (d.store) {
        d.survey = d.store->survey();  // a lone store carries its survey
    } else {
        d.survey = defaultSurveyFor(d.info.shape);
        d.survey.name = d.volumePath.stem().string();
    }
    return d;
}

void checkDatasetTarget(const fs::path& target, ExistingDataset existing) {
    std::error_code ec;
    const auto status = fs::status(target, ec);
    if (!fs::exists(status)) return;
    if (!fs::is_directory(status))
        throw Error(target.string(), "exists and is not a folder; choose a folder for the dataset");
    bool empty = true;
    for (fs::directory_iterator it(target, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (!isDatasetFile(name))
            throw Error(target.string(),
                        "holds files that are not part of a Penumbra dataset (" + name +
                            "), which replacing it would delete; choose a new or empty folder");
        empty = false;
    }
    if (ec) throw Error(target.string(), "cannot read the folder: " + ec.message());
    if (!empty && existing == ExistingDataset::Refuse)
        throw DatasetExistsError(target.string(), "already holds a dataset; not replaced");
}

DatasetWriter::DatasetWriter(const fs::path& target, ExistingDataset existing)
    : staging_((checkDatasetTarget(target, existing), target)) {}

Error DatasetWriter::errorForTarget(const Error& error) const {
    const std::string staging = folder().string(), path = error.path();
    if (path.rfind(staging, 0) != 0) return error;
    return Error(target().string() + path.substr(staging.size()), error.problem());
}

void DatasetWriter::commit(const std::string& writtenBy, const StagedFolder::Observer& observer) {
    nlohmann::json files = nlohmann::json::array();
    std::error_code ec;
    for (fs::directory_iterator it(folder(), ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (name.empty() || name[0] == '.' || !it->is_regular_file()) continue;
        files.push_back({{"name", name}, {"bytes", fs::file_size(it->path())}});
    }
    if (ec) throw Error(folder().string(), "cannot list the new dataset: " + ec.message());
    std::sort(files.begin(), files.end(),
              [](const auto& a, const auto& b) { return a["name"] < b["name"]; });
    const nlohmann::json manifest{{"format", kManifestFormat},
                                  {"version", kManifestVersion},
                                  {"written_by", writtenBy},
                                  {"files", files}};
    writeFileAtomically(folder() / kDatasetManifestName, manifest.dump(2) + "\n");
    checkManifest(folder());  // what the swap puts in place must open
    staging_.commit(observer);
}

}  // namespace penumbra
