#include "penumbra/store/Hdf5Store.h"

#include <fcntl.h>
#include <hdf5.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <mutex>
#include <optional>
#include <utility>

#include "penumbra/core/AtomicFile.h"
#include "penumbra/core/Error.h"
#include "penumbra/core/FileChecks.h"
#include "penumbra/survey/SurveyJson.h"

namespace penumbra {
namespace fs = std::filesystem;

namespace {

constexpr const char* kFormatName = "penumbra-volume-store";
constexpr int64_t kFormatVersion = 1;

// HDF5 prints its error stack to stderr by default; Penumbra reports errors itself, with the file
// named, so the printing is switched off once, and the innermost message is kept for the user.
void silenceHdf5() {
    static std::once_flag once;
    std::call_once(once, [] { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); });
}

std::string hdf5Message() {
    std::string message;
    H5Ewalk2(
        H5E_DEFAULT, H5E_WALK_UPWARD,
        [](unsigned, const H5E_error2_t* e, void* data) -> herr_t {
            auto& out = *static_cast<std::string*>(data);
            if (out.empty() && e->desc && *e->desc) out = e->desc;
            return 0;
        },
        &message);
    H5Eclear2(H5E_DEFAULT);
    // A failed system call's description holds a dump of its arguments; the system's own words
    // ("No space left on device") are what the user needs.
    const std::string marker = "error message = '";
    if (const auto at = message.find(marker); at != std::string::npos) {
        const auto begin = at + marker.size();
        const auto end = message.find('\'', begin);
        if (end != std::string::npos) return message.substr(begin, end - begin);
    }
    return message;
}

// One HDF5 identifier, closed with the right function when it goes out of scope.
class Handle {
  public:
    Handle() = default;
    Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
    Handle(Handle&& o) noexcept : id_(std::exchange(o.id_, H5I_INVALID_HID)), close_(o.close_) {}
    Handle& operator=(Handle&& o) noexcept {
        reset();
        id_ = std::exchange(o.id_, H5I_INVALID_HID);
        close_ = o.close_;
        return *this;
    }
    ~Handle() { reset(); }
    void reset() {
        if (id_ >= 0 && close_) close_(id_);
        id_ = H5I_INVALID_HID;
    }
    hid_t get() const { return id_; }
    hid_t release() { return std::exchange(id_, H5I_INVALID_HID); }
    bool valid() const { return id_ >= 0; }

  private:
    hid_t id_ = H5I_INVALID_HID;
    herr_t (*close_)(hid_t) = nullptr;
};

hid_t check(hid_t id, const fs::path& path, const std::string& what) {
    if (id < 0) {
        const std::string detail = hdf5Message();
        throw Error(path.string(), what + (detail.empty() ? "" : ": " + detail));
    }
    return id;
}

Handle checked(hid_t id, herr_t (*close)(hid_t), const fs::path& path, const std::string& what) {
    return Handle(check(id, path, what), close);
}

hid_t memoryType(VoxelType type) {
    return type == VoxelType::Float32 ? H5T_NATIVE_FLOAT : H5T_NATIVE_UINT8;
}

std::string levelName(int level) {
    return "levels/" + std::to_string(level);
}

// --- attributes --------------------------------------------------------------------------------

void writeAttribute(hid_t object, const char* name, hid_t fileType, hid_t memType,
                    const void* values, hsize_t count, const fs::path& path) {
    Handle space = count == 1 ? checked(H5Screate(H5S_SCALAR), H5Sclose, path, "attribute space")
                              : checked(H5Screate_simple(1, &count, nullptr), H5Sclose, path,
                                        "attribute space");
    Handle attribute =
        checked(H5Acreate2(object, name, fileType, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                path, std::string("writing attribute ") + name);
    check(H5Awrite(attribute.get(), memType, values), path,
          std::string("writing attribute ") + name);
}

void writeDouble(hid_t object, const char* name, double value, const fs::path& path) {
    writeAttribute(object, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value, 1, path);
}
void writeDoubles(hid_t object, const char* name, const std::vector<double>& values,
                  const fs::path& path) {
    writeAttribute(object, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, values.data(), values.size(),
                   path);
}
void writeInteger(hid_t object, const char* name, int64_t value, const fs::path& path) {
    writeAttribute(object, name, H5T_STD_I64LE, H5T_NATIVE_INT64, &value, 1, path);
}
void writeIntegers(hid_t object, const char* name, const std::vector<int64_t>& values,
                   const fs::path& path) {
    writeAttribute(object, name, H5T_STD_I64LE, H5T_NATIVE_INT64, values.data(), values.size(),
                   path);
}
void writeString(hid_t object, const char* name, const std::string& value, const fs::path& path) {
    // A variable-length UTF-8 string, which h5py reads as str.
    Handle type = checked(H5Tcopy(H5T_C_S1), H5Tclose, path, "string type");
    H5Tset_size(type.get(), H5T_VARIABLE);
    H5Tset_cset(type.get(), H5T_CSET_UTF8);
    const char* text = value.c_str();
    writeAttribute(object, name, type.get(), type.get(), &text, 1, path);
}

bool hasAttribute(hid_t object, const char* name) {
    return H5Aexists(object, name) > 0;
}

[[noreturn]] void badAttribute(const fs::path& path, const char* name) {
    throw Error(path.string(), std::string("not a valid Penumbra volume store: attribute ") + name +
                                   " is missing or has the wrong type");
}

// Reads `count` numbers of an attribute (converted by HDF5 to the memory type).
void readNumbers(hid_t object, const char* name, hid_t memType, void* out, hsize_t count,
                 const fs::path& path) {
    if (!hasAttribute(object, name)) badAttribute(path, name);
    Handle attribute(H5Aopen(object, name, H5P_DEFAULT), H5Aclose);
    if (!attribute.valid()) badAttribute(path, name);
    Handle space(H5Aget_space(attribute.get()), H5Sclose);
    Handle type(H5Aget_type(attribute.get()), H5Tclose);
    const hssize_t n = H5Sget_simple_extent_npoints(space.get());
    const H5T_class_t cls = H5Tget_class(type.get());
    if (n != static_cast<hssize_t>(count) || (cls != H5T_INTEGER && cls != H5T_FLOAT))
        badAttribute(path, name);
    if (H5Aread(attribute.get(), memType, out) < 0) {
        hdf5Message();
        badAttribute(path, name);
    }
}

double readDouble(hid_t object, const char* name, const fs::path& path) {
    double v = 0;
    readNumbers(object, name, H5T_NATIVE_DOUBLE, &v, 1, path);
    return v;
}
int64_t readInteger(hid_t object, const char* name, const fs::path& path) {
    int64_t v = 0;
    readNumbers(object, name, H5T_NATIVE_INT64, &v, 1, path);
    return v;
}

std::string readString(hid_t object, const char* name, const fs::path& path) {
    if (!hasAttribute(object, name)) badAttribute(path, name);
    Handle attribute(H5Aopen(object, name, H5P_DEFAULT), H5Aclose);
    Handle type(attribute.valid() ? H5Aget_type(attribute.get()) : H5I_INVALID_HID, H5Tclose);
    if (!type.valid() || H5Tget_class(type.get()) != H5T_STRING) badAttribute(path, name);
    if (H5Tis_variable_str(type.get()) > 0) {  // written by h5py, say
        Handle memType(H5Tget_native_type(type.get(), H5T_DIR_DEFAULT), H5Tclose);
        char* text = nullptr;
        if (H5Aread(attribute.get(), memType.get(), &text) < 0 || !text) badAttribute(path, name);
        std::string value(text);
        H5free_memory(text);
        return value;
    }
    const std::size_t size = H5Tget_size(type.get());
    std::string value(size, '\0');
    if (H5Aread(attribute.get(), type.get(), value.data()) < 0) badAttribute(path, name);
    value.resize(std::strlen(value.c_str()));
    return value;
}

// --- the file's whole-volume attributes ----------------------------------------------------------

void writeSurveyAttributes(hid_t root, const Survey& s, const fs::path& path) {
    writeString(root, "survey_json", toJson(s).dump(), path);
    writeIntegers(root, "inline_range", {s.inlines.first, s.inlines.last, s.inlines.step}, path);
    writeIntegers(root, "crossline_range",
                  {s.crosslines.first, s.crosslines.last, s.crosslines.step}, path);
    writeDoubles(root, "z_axis", {s.z.start, s.z.step, double(s.z.count)}, path);
    writeString(root, "z_domain", toString(s.z.domain), path);
    writeString(root, "z_unit", toString(s.z.unit), path);
    const AffineTransform& t = s.transform;
    writeDoubles(root, "xy_transform",
                 {t.x0, t.xPerInline, t.xPerCrossline, t.y0, t.yPerInline, t.yPerCrossline}, path);
    writeString(root, "crs", s.epsg ? "EPSG:" + std::to_string(*s.epsg) : std::string(), path);
}

void writeStatistics(hid_t file, const VolumeStatistics& st, const fs::path& path) {
    Handle group = checked(H5Gcreate2(file, "statistics", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                           H5Gclose, path, "creating the statistics group");
    writeDouble(group.get(), "min", st.min, path);
    writeDouble(group.get(), "max", st.max, path);
    writeDouble(group.get(), "mean", st.mean, path);
    writeDouble(group.get(), "rms", st.rms, path);
    writeInteger(group.get(), "count", static_cast<int64_t>(st.count), path);
    const hsize_t bins = std::max<std::size_t>(st.histogram.size(), 1);
    std::vector<uint64_t> histogram = st.histogram;
    histogram.resize(bins, 0);
    Handle space = checked(H5Screate_simple(1, &bins, nullptr), H5Sclose, path, "histogram space");
    Handle data = checked(H5Dcreate2(group.get(), "histogram", H5T_STD_U64LE, space.get(),
                                     H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                          H5Dclose, path, "writing the histogram");
    check(H5Dwrite(data.get(), H5T_NATIVE_UINT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, histogram.data()),
          path, "writing the histogram");
}

// A store holds its own data only. Each step of `name` must be a hard link, checked before
// anything follows it: an external link reads another file (or blocks forever opening a FIFO),
// and a soft link can point anywhere in the file. Throws for such a link; false when a step is
// missing (the caller says what is missing).
bool ownObjectExists(hid_t root, const std::string& name, const fs::path& path) {
    std::string prefix;
    for (std::size_t begin = 0; begin <= name.size();) {
        std::size_t end = name.find('/', begin);
        if (end == std::string::npos) end = name.size();
        prefix += (prefix.empty() ? "" : "/") + name.substr(begin, end - begin);
        begin = end + 1;
        if (H5Lexists(root, prefix.c_str(), H5P_DEFAULT) <= 0) {
            H5Eclear2(H5E_DEFAULT);
            return false;
        }
        H5L_info_t info{};
        if (H5Lget_info(root, prefix.c_str(), &info, H5P_DEFAULT) < 0)
            throw Error(path.string(), "cannot read the link '" + prefix + "': " + hdf5Message());
        if (info.type != H5L_TYPE_HARD)
            throw Error(path.string(),
                        "'" + prefix + "' is " +
                            (info.type == H5L_TYPE_EXTERNAL ? "an external link to another file"
                                                            : "a soft link") +
                            ": a volume store must hold its own data, so it is refused");
    }
    return true;
}

VolumeStatistics readStatistics(hid_t file, const fs::path& path) {
    if (!ownObjectExists(file, "statistics/histogram", path))
        badAttribute(path, "statistics/histogram");
    Handle group(H5Gopen2(file, "statistics", H5P_DEFAULT), H5Gclose);
    if (!group.valid()) badAttribute(path, "statistics");
    VolumeStatistics st;
    st.min = readDouble(group.get(), "min", path);
    st.max = readDouble(group.get(), "max", path);
    st.mean = readDouble(group.get(), "mean", path);
    st.rms = readDouble(group.get(), "rms", path);
    st.count = static_cast<uint64_t>(readInteger(group.get(), "count", path));
    Handle data(H5Dopen2(group.get(), "histogram", H5P_DEFAULT), H5Dclose);
    if (!data.valid()) badAttribute(path, "statistics/histogram");
    {
        // Read whole as stored: a filtered or chunked histogram is not one this writer makes.
        Handle create(H5Dget_create_plist(data.get()), H5Pclose);
        if (!create.valid() || H5Pget_layout(create.get()) != H5D_CONTIGUOUS)
            badAttribute(path, "statistics/histogram");
    }
    Handle space(H5Dget_space(data.get()), H5Sclose);
    const hssize_t bins = H5Sget_simple_extent_npoints(space.get());
    if (H5Sget_simple_extent_ndims(space.get()) != 1 || bins < 1 || bins > (1 << 20))
        badAttribute(path, "statistics/histogram");
    st.histogram.resize(static_cast<std::size_t>(bins));
    if (H5Dread(data.get(), H5T_NATIVE_UINT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, st.histogram.data()) <
        0)
        throw Error(path.string(), "cannot read statistics/histogram: " + hdf5Message());
    return st;
}

// Selects a box in a level's file space; refuses one outside the level.
Handle selectBox(hid_t dataset, const VoxelBox& box, const VolumeShape& shape, const fs::path& path,
                 int level) {
    const std::array<int64_t, 3> dims{shape.inlines, shape.crosslines, shape.samples};
    for (int a = 0; a < 3; ++a)
        if (box.begin[a] < 0 || box.size[a] < 0 || box.begin[a] + box.size[a] > dims[a])
            throw Error(path.string(), "box outside level " + std::to_string(level) + " (" +
                                           std::to_string(shape.inlines) + " × " +
                                           std::to_string(shape.crosslines) + " × " +
                                           std::to_string(shape.samples) + ")");
    Handle space = checked(H5Dget_space(dataset), H5Sclose, path, "level space");
    const hsize_t start[3] = {hsize_t(box.begin[0]), hsize_t(box.begin[1]), hsize_t(box.begin[2])};
    const hsize_t count[3] = {hsize_t(box.size[0]), hsize_t(box.size[1]), hsize_t(box.size[2])};
    check(H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr), path,
          "selecting a box");
    return space;
}

Handle memorySpace(const VoxelBox& box, const fs::path& path) {
    const hsize_t count[3] = {hsize_t(box.size[0]), hsize_t(box.size[1]), hsize_t(box.size[2])};
    return checked(H5Screate_simple(3, count, nullptr), H5Sclose, path, "memory space");
}

// --- reading -------------------------------------------------------------------------------------

class Hdf5Store final : public VolumeStore {
  public:
    explicit Hdf5Store(const fs::path& path) : path_(path) {
        silenceHdf5();
        // stat first: H5Fopen would block forever on a FIFO.
        if (const auto problem = notARegularFile(path)) throw Error(path.string(), *problem);
        const htri_t isHdf5 = H5Fis_hdf5(path.c_str());
        if (isHdf5 <= 0) {
            hdf5Message();
            throw Error(path.string(), "not an HDF5 file (a Penumbra volume store is one)");
        }
        Handle access = checked(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, path, "file access");
        // No chunk cache: reads are of whole bricks (the brick cache keeps them) or of slices,
        // and a cache would make HDF5 read every chunk a slice crosses whole, 64× the bytes an
        // inline needs of a 64³ brick, where without it an uncompressed chunk's selected bytes
        // are read alone (docs/performance.md). A compressed chunk is still decoded once per
        // read.
        H5Pset_cache(access.get(), 0, 0, 0, 1.0);
        file_ = checked(H5Fopen(path.c_str(), H5F_ACC_RDONLY, access.get()), H5Fclose, path,
                        "cannot open the volume store (damaged or truncated HDF5 file)");
        const hid_t root = file_.get();
        if (!hasAttribute(root, "format") || readString(root, "format", path) != kFormatName)
            throw Error(path.string(), "an HDF5 file, but not a Penumbra volume store");
        const int64_t version = readInteger(root, "version", path);
        if (version < 1 || version > kFormatVersion)
            throw Error(path.string(), "volume store version " + std::to_string(version) +
                                           " is newer than this Penumbra reads (" +
                                           std::to_string(kFormatVersion) + ")");
        const std::string typeName = readString(root, "voxel_type", path);
        if (typeName == "uint8")
            layout_.type = VoxelType::UInt8;
        else if (typeName == "float32")
            layout_.type = VoxelType::Float32;
        else
            throw Error(path.string(), "unsupported voxel type '" + typeName + "'");
        layout_.mapping = {readDouble(root, "value_offset", path),
                           readDouble(root, "value_scale", path)};
        const int64_t brick = readInteger(root, "brick_size", path);
        if (brick < 1 || brick > 4096) badAttribute(path, "brick_size");
        layout_.brickSize = static_cast<int>(brick);
        layout_.compression = readString(root, "compression", path) == "deflate"
                                  ? StoreCompression::Deflate
                                  : StoreCompression::None;
        int64_t dims[3];
        readNumbers(root, "shape", H5T_NATIVE_INT64, dims, 3, path);
        if (dims[0] < 1 || dims[1] < 1 || dims[2] < 1) badAttribute(path, "shape");
        const int64_t levelCount = readInteger(root, "level_count", path);
        const auto expected = levelShapes({dims[0], dims[1], dims[2]});
        const bool stagingStore = levelCount == 1;  // level 0 only, as an import's staging file
        if (levelCount != static_cast<int64_t>(expected.size()) && !stagingStore)
            throw Error(path.string(), "has " + std::to_string(levelCount) +
                                           " levels where its shape needs " +
                                           std::to_string(expected.size()));
        layout_.levels.assign(expected.begin(), expected.begin() + levelCount);
        for (int level = 0; level < levelCount; ++level) {
            const std::string name = levelName(level);
            if (!ownObjectExists(root, name, path))
                throw Error(path.string(), "level " + std::to_string(level) + " is missing");
            Handle data = checked(H5Dopen2(root, name.c_str(), H5P_DEFAULT), H5Dclose, path,
                                  "cannot open level " + std::to_string(level));
            Handle space(H5Dget_space(data.get()), H5Sclose);
            hsize_t found[3] = {};
            if (H5Sget_simple_extent_ndims(space.get()) != 3 ||
                H5Sget_simple_extent_dims(space.get(), found, nullptr) != 3)
                throw Error(path.string(), "level " + std::to_string(level) + " is not 3D");
            const VolumeShape& s = layout_.levels[static_cast<std::size_t>(level)];
            if (found[0] != hsize_t(s.inlines) || found[1] != hsize_t(s.crosslines) ||
                found[2] != hsize_t(s.samples))
                throw Error(path.string(),
                            "level " + std::to_string(level) + " has the wrong shape");
            Handle type(H5Dget_type(data.get()), H5Tclose);
            const bool isFloat = H5Tget_class(type.get()) == H5T_FLOAT;
            if (isFloat != (layout_.type == VoxelType::Float32))
                throw Error(path.string(),
                            "level " + std::to_string(level) + " does not hold " + typeName);
            Handle create(H5Dget_create_plist(data.get()), H5Pclose);
            std::array<hsize_t, 3> chunk{};
            if (!create.valid() || H5Pget_layout(create.get()) != H5D_CHUNKED ||
                H5Pget_chunk(create.get(), 3, chunk.data()) != 3 || chunk[0] == 0 ||
                chunk[1] == 0 || chunk[2] == 0)
                throw Error(path.string(), "level " + std::to_string(level) + " is not chunked");
            chunks_.push_back({int64_t(chunk[0]), int64_t(chunk[1]), int64_t(chunk[2])});
            filters_.push_back(levelFilters(create.get(), level));
            levels_.push_back(std::move(data));
        }
        statistics_ = readStatistics(root, path);
        survey_ = surveyFromJson(
            [&] {
                const auto j =
                    nlohmann::json::parse(readString(root, "survey_json", path), nullptr, false);
                if (j.is_discarded()) badAttribute(path, "survey_json");
                return j;
            }(),
            path.string() + " (survey_json)");
        if (survey_.inlines.count() != dims[0] || survey_.crosslines.count() != dims[1] ||
            survey_.z.count != dims[2])
            throw Error(path.string(), "survey geometry does not match the volume's shape");
    }

    const fs::path& path() const override { return path_; }
    const StoreLayout& layout() const override { return layout_; }
    const VolumeStatistics& statistics() const override { return statistics_; }
    const Survey& survey() const override { return survey_; }

    void read(int level, const VoxelBox& box, std::byte* out) const override {
        if (level < 0 || level >= static_cast<int>(levels_.size()))
            throw Error(path_.string(), "has no level " + std::to_string(level));
        const hid_t data = levels_[static_cast<std::size_t>(level)].get();
        const VolumeShape& shape = layout_.levels[static_cast<std::size_t>(level)];
        Handle fileSpace = selectBox(data, box, shape, path_, level);
        // Without a chunk cache HDF5 reads a chunk's selected bytes alone, one read per run
        // contiguous in both the file and memory: right for a box a few inlines thin whose runs
        // in the file are a page or more (an inline slice: 16 KiB of each 64³ float32 brick, a
        // 64th of it), ruinous for a crossline's 256-byte runs, a time slice's single samples or
        // a slab of whole bricks (4096 reads a brick). Those read whole chunks, one read each,
        // and copy out what the box holds.
        const std::array<int64_t, 3>& chunk = chunks_[static_cast<std::size_t>(level)];
        int64_t run = std::min(box.size[2], chunk[2]);
        if (box.size[2] >= chunk[2]) run *= std::min(box.size[1], chunk[1]);
        const bool thin = box.size[0] * 4 <= chunk[0];
        // A filtered chunk is decoded here, never by HDF5, whose decoding trusts a chunk's
        // decoded size (issue "Daily-use defects" 3.4): so filtered levels read by whole chunks.
        if (filters_[std::size_t(level)].any() ||
            (!(thin && run * int64_t(voxelBytes(layout_.type)) >= 4096) && box.voxelCount() > 0)) {
            readByChunks(level, box, out);
            return;
        }
        forEachChunk(level, box, [&](const std::array<int64_t, 3>& index) {
            storedChunk(level, index);  // checks that it holds a whole chunk
        });
        Handle memSpace = memorySpace(box, path_);
        check(H5Dread(data, memoryType(layout_.type), memSpace.get(), fileSpace.get(), H5P_DEFAULT,
                      out),
              path_, "cannot read level " + std::to_string(level) + " (damaged file?)");
    }

  private:
    // The filters a level's chunks went through: none, deflate, or shuffle then deflate (what
    // the writer makes); any other pipeline is refused at open.
    struct Filters {
        int shuffle = -1, deflate = -1;  // index in the pipeline, or -1
        bool any() const { return shuffle >= 0 || deflate >= 0; }
    };

    Filters levelFilters(hid_t create, int level) const {
        Filters f;
        const int count = H5Pget_nfilters(create);
        for (int i = 0; i < count; ++i) {
            unsigned flags = 0, config = 0;
            std::size_t values = 0;
            char name[64] = {};
            const H5Z_filter_t id = H5Pget_filter2(create, unsigned(i), &flags, &values, nullptr,
                                                   sizeof name, name, &config);
            if (id == H5Z_FILTER_SHUFFLE && i == 0 && count == 2)
                f.shuffle = i;
            else if (id == H5Z_FILTER_DEFLATE && i == count - 1)
                f.deflate = i;
            else
                throw Error(path_.string(), "level " + std::to_string(level) +
                                                " uses an HDF5 filter this reader does not know");
        }
        return f;
    }

    template <typename Visit>
    void forEachChunk(int level, const VoxelBox& box, Visit&& visit) const {
        const std::array<int64_t, 3>& chunk = chunks_[static_cast<std::size_t>(level)];
        std::array<int64_t, 3> first{}, last{};
        for (int a = 0; a < 3; ++a) {
            first[a] = box.begin[a] / chunk[a];
            last[a] = (box.begin[a] + box.size[a] - 1) / chunk[a];
        }
        for (int64_t i = first[0]; i <= last[0]; ++i)
            for (int64_t j = first[1]; j <= last[1]; ++j)
                for (int64_t k = first[2]; k <= last[2]; ++k) visit({i, j, k});
    }

    std::string chunkName(int level, const std::array<int64_t, 3>& index) const {
        return "brick (" + std::to_string(index[0]) + ", " + std::to_string(index[1]) + ", " +
               std::to_string(index[2]) + ") of level " + std::to_string(level);
    }

    std::size_t chunkBytes(int level) const {
        const std::array<int64_t, 3>& c = chunks_[static_cast<std::size_t>(level)];
        return std::size_t(c[0] * c[1] * c[2]) * voxelBytes(layout_.type);
    }

    // A chunk's stored size and filter mask, checked against what a chunk of this level can
    // be: exactly a chunk unfiltered, at most deflate's bound for a chunk compressed.
    struct Stored {
        unsigned mask = 0;
        std::size_t bytes = 0;
    };
    Stored storedChunk(int level, const std::array<int64_t, 3>& index) const {
        const std::array<int64_t, 3>& c = chunks_[static_cast<std::size_t>(level)];
        const hsize_t offset[3] = {hsize_t(index[0] * c[0]), hsize_t(index[1] * c[1]),
                                   hsize_t(index[2] * c[2])};
        unsigned mask = 0;
        haddr_t address = HADDR_UNDEF;
        hsize_t size = 0;
        if (H5Dget_chunk_info_by_coord(levels_[std::size_t(level)].get(), offset, &mask, &address,
                                       &size) < 0)
            throw Error(path_.string(),
                        "cannot find " + chunkName(level, index) + ": " + hdf5Message());
        if (address == HADDR_UNDEF || size == 0)
            throw Error(path_.string(), chunkName(level, index) + " is missing (damaged file)");
        const Filters& f = filters_[std::size_t(level)];
        const bool deflated = f.deflate >= 0 && !(mask & (1u << f.deflate));
        const std::size_t whole = chunkBytes(level);
        if (deflated ? size > compressBound(uLong(whole)) : size != whole)
            throw Error(path_.string(),
                        chunkName(level, index) + " is stored in " + std::to_string(size) +
                            " bytes, where a brick of " + std::to_string(whole) + " bytes " +
                            (deflated ? "compresses to at most " +
                                            std::to_string(compressBound(uLong(whole)))
                                      : std::string("needs exactly that")) +
                            " (damaged file)");
        return {mask, std::size_t(size)};
    }

    // One whole chunk into `out` (chunkBytes(level)), decoded here: the stored bytes read raw,
    // inflated into exactly a chunk (a stream that ends short of it, or holds more, is damage,
    // not a smaller or larger brick), then un-shuffled.
    void readChunk(int level, const std::array<int64_t, 3>& index, std::byte* out,
                   std::vector<std::byte>& raw, std::vector<std::byte>& inflated) const {
        const Stored stored = storedChunk(level, index);
        const Filters& f = filters_[std::size_t(level)];
        const std::array<int64_t, 3>& c = chunks_[static_cast<std::size_t>(level)];
        const hsize_t offset[3] = {hsize_t(index[0] * c[0]), hsize_t(index[1] * c[1]),
                                   hsize_t(index[2] * c[2])};
        const bool deflated = f.deflate >= 0 && !(stored.mask & (1u << f.deflate));
        const bool shuffled = f.shuffle >= 0 && !(stored.mask & (1u << f.shuffle));
        const std::size_t whole = chunkBytes(level);
        raw.resize(stored.bytes);
        uint32_t mask = 0;
        check(H5Dread_chunk(levels_[std::size_t(level)].get(), H5P_DEFAULT, offset, &mask,
                            raw.data()),
              path_, "cannot read " + chunkName(level, index) + " (damaged file?)");
        std::byte* decoded = shuffled ? (inflated.resize(whole), inflated.data()) : out;
        if (deflated) {
            z_stream z{};
            if (inflateInit(&z) != Z_OK) throw Error(path_.string(), "cannot start inflate");
            z.next_in = reinterpret_cast<Bytef*>(raw.data());
            z.avail_in = uInt(raw.size());
            z.next_out = reinterpret_cast<Bytef*>(decoded);
            z.avail_out = uInt(whole);
            const int result = inflate(&z, Z_FINISH);
            const std::size_t produced = z.total_out;
            inflateEnd(&z);
            if (result != Z_STREAM_END || produced != whole)
                throw Error(path_.string(),
                            chunkName(level, index) +
                                (result == Z_STREAM_END
                                     ? " decodes to " + std::to_string(produced) + " bytes"
                                 : result == Z_BUF_ERROR && produced == whole
                                     ? " decodes to more than a brick"
                                     : std::string(" does not decode (damaged deflate "
                                                   "stream)")) +
                                ", where a brick holds " + std::to_string(whole) +
                                " (damaged file)");
        } else {
            std::memcpy(decoded, raw.data(), whole);  // storedChunk checked the size
        }
        if (shuffled) {
            // HDF5's shuffle stores byte b of every element together: undo it.
            const std::size_t size = voxelBytes(layout_.type), n = whole / size;
            for (std::size_t b = 0; b < size; ++b)
                for (std::size_t e = 0; e < n; ++e) out[e * size + b] = decoded[b * n + e];
        }
    }

    void readByChunks(int level, const VoxelBox& box, std::byte* out) const {
        const VolumeShape& shape = layout_.levels[static_cast<std::size_t>(level)];
        const std::array<int64_t, 3> dims{shape.inlines, shape.crosslines, shape.samples};
        const std::array<int64_t, 3>& chunk = chunks_[static_cast<std::size_t>(level)];
        const std::size_t bytes = voxelBytes(layout_.type);
        std::vector<std::byte> buffer(chunkBytes(level)), raw, inflated;
        forEachChunk(level, box, [&](const std::array<int64_t, 3>& index) {
            const int64_t i = index[0], j = index[1], k = index[2];
            // The whole chunk as stored (edge chunks too: HDF5 stores them whole), then
            // the overlap with the box.
            readChunk(level, index, buffer.data(), raw, inflated);
            VoxelBox whole{{i * chunk[0], j * chunk[1], k * chunk[2]}, {}};
            for (int a = 0; a < 3; ++a)
                whole.size[a] = std::min(chunk[a], dims[a] - whole.begin[a]);
            std::array<int64_t, 3> lo{}, hi{};
            for (int a = 0; a < 3; ++a) {
                lo[a] = std::max(whole.begin[a], box.begin[a]);
                hi[a] = std::min(whole.begin[a] + whole.size[a], box.begin[a] + box.size[a]);
            }
            const std::size_t runBytes = std::size_t(hi[2] - lo[2]) * bytes;
            for (int64_t il = lo[0]; il < hi[0]; ++il)
                for (int64_t xl = lo[1]; xl < hi[1]; ++xl) {
                    const int64_t from =
                        ((il - whole.begin[0]) * chunk[1] + (xl - whole.begin[1])) * chunk[2] +
                        (lo[2] - whole.begin[2]);
                    const int64_t to =
                        ((il - box.begin[0]) * box.size[1] + (xl - box.begin[1])) * box.size[2] +
                        (lo[2] - box.begin[2]);
                    std::memcpy(out + std::size_t(to) * bytes,
                                buffer.data() + std::size_t(from) * bytes, runBytes);
                }
        });
    }

    fs::path path_;
    Handle file_;
    std::vector<Handle> levels_;
    std::vector<std::array<int64_t, 3>> chunks_;  // chunk dims per level
    std::vector<Filters> filters_;                // per level
    StoreLayout layout_;
    VolumeStatistics statistics_;
    Survey survey_;
};

}  // namespace

std::unique_ptr<VolumeStore> openHdf5Store(const fs::path& path) {
    return std::make_unique<Hdf5Store>(path);
}

// --- writing -------------------------------------------------------------------------------------

struct Hdf5StoreWriter::Impl {
    fs::path path, temporary;
    VolumeShape shape;
    VoxelType type;
    ValueMapping mapping;
    StoreWriteOptions options;
    std::vector<VolumeShape> levels;
    Handle file;
    struct Level {
        Handle data;
        std::vector<std::byte> layer;  // up to brickSize inlines waiting to be written
        int64_t layerInlines = 0;
        int64_t written = 0;              // inlines of this level written to the file
        std::vector<std::byte> unpaired;  // an inline waiting for its pair (next level)
        bool hasUnpaired = false;
        std::vector<std::byte> coarse;  // scratch for the next level's inline
    };
    std::vector<Level> state;
    int64_t appended = 0;
    bool finished = false, committed = false;

    std::size_t inlineBytes(int level) const {
        const VolumeShape& s = levels[static_cast<std::size_t>(level)];
        return static_cast<std::size_t>(s.crosslines * s.samples) * voxelBytes(type);
    }

    void flush(int level) {
        Level& l = state[static_cast<std::size_t>(level)];
        if (l.layerInlines == 0) return;
        const VolumeShape& s = levels[static_cast<std::size_t>(level)];
        const VoxelBox box{{l.written, 0, 0}, {l.layerInlines, s.crosslines, s.samples}};
        Handle fileSpace = selectBox(l.data.get(), box, s, temporary, level);
        Handle memSpace = memorySpace(box, temporary);
        check(H5Dwrite(l.data.get(), memoryType(type), memSpace.get(), fileSpace.get(), H5P_DEFAULT,
                       l.layer.data()),
              path, "cannot write level " + std::to_string(level));
        l.written += l.layerInlines;
        l.layerInlines = 0;
    }

    void appendInline(int level, const std::byte* voxels) {
        Level& l = state[static_cast<std::size_t>(level)];
        const std::size_t bytes = inlineBytes(level);
        std::memcpy(l.layer.data() + static_cast<std::size_t>(l.layerInlines) * bytes, voxels,
                    bytes);
        if (++l.layerInlines == options.brickSize) flush(level);
        if (level + 1 >= static_cast<int>(levels.size())) return;
        if (!l.hasUnpaired) {
            std::memcpy(l.unpaired.data(), voxels, bytes);
            l.hasUnpaired = true;
            return;
        }
        const VolumeShape& s = levels[static_cast<std::size_t>(level)];
        downsampleInlines(type, l.unpaired.data(), voxels, s.crosslines, s.samples,
                          l.coarse.data());
        l.hasUnpaired = false;
        appendInline(level + 1, l.coarse.data());
    }
};

Hdf5StoreWriter::Hdf5StoreWriter(fs::path path, VolumeShape shape, VoxelType type,
                                 ValueMapping mapping, StoreWriteOptions options)
    : impl_(std::make_unique<Impl>()) {
    silenceHdf5();
    Impl& m = *impl_;
    if (shape.inlines < 1 || shape.crosslines < 1 || shape.samples < 1)
        throw Error(path.string(), "cannot store an empty volume");
    if (options.brickSize < 1 || options.brickSize > 4096)
        throw Error(path.string(), "brick size must be 1 to 4096 voxels");
    m.path = std::move(path);
    m.temporary = temporaryPathFor(m.path, "tmp");
    m.shape = shape;
    m.type = type;
    m.mapping = mapping;
    m.options = options;
    m.levels = options.coarseLevels ? levelShapes(shape) : std::vector<VolumeShape>{shape};
    // The HDF5 1.10 file format, whose fixed-size chunked datasets index their chunks with a
    // fixed array (one entry per chunk: a lookup is an offset, not a walk down the 1.8 format's
    // B-tree). Readable by HDF5 1.10 and later (h5py, ParaView, xarray today).
    Handle access = checked(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, m.path, "file access");
    check(H5Pset_libver_bounds(access.get(), H5F_LIBVER_V110, H5F_LIBVER_V110), m.path,
          "file format version");
    m.file = checked(H5Fcreate(m.temporary.c_str(), H5F_ACC_EXCL, H5P_DEFAULT, access.get()),
                     H5Fclose, m.path, "cannot create the volume store");
    Handle group =
        checked(H5Gcreate2(m.file.get(), "levels", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                m.path, "creating the levels group");
    for (std::size_t level = 0; level < m.levels.size(); ++level) {
        const VolumeShape& s = m.levels[level];
        const hsize_t dims[3] = {hsize_t(s.inlines), hsize_t(s.crosslines), hsize_t(s.samples)};
        const hsize_t brick = hsize_t(options.brickSize);
        const hsize_t chunk[3] = {std::min(brick, dims[0]), std::min(brick, dims[1]),
                                  std::min(brick, dims[2])};
        Handle space = checked(H5Screate_simple(3, dims, nullptr), H5Sclose, m.path, "level space");
        Handle create = checked(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, m.path, "level layout");
        check(H5Pset_chunk(create.get(), 3, chunk), m.path, "level chunks");
        if (options.compression == StoreCompression::Deflate) {
            // Shuffling the bytes of float32 first gives deflate runs of similar exponents.
            if (type == VoxelType::Float32) H5Pset_shuffle(create.get());
            check(H5Pset_deflate(create.get(), unsigned(std::clamp(options.deflateLevel, 1, 9))),
                  m.path, "deflate filter");
        }
        H5Pset_fill_time(create.get(), H5D_FILL_TIME_NEVER);  // every voxel is written
        const std::string name = std::to_string(level);
        Impl::Level l;
        l.data = checked(H5Dcreate2(group.get(), name.c_str(),
                                    type == VoxelType::Float32 ? H5T_IEEE_F32LE : H5T_STD_U8LE,
                                    space.get(), H5P_DEFAULT, create.get(), H5P_DEFAULT),
                         H5Dclose, m.path, "creating level " + name);
        writeInteger(l.data.get(), "level", int64_t(level), m.path);
        writeInteger(l.data.get(), "downsampling", int64_t(1) << level, m.path);
        const std::size_t bytes = m.inlineBytes(int(level));
        l.layer.resize(bytes * std::size_t(options.brickSize));
        if (level + 1 < m.levels.size()) {
            l.unpaired.resize(bytes);
            l.coarse.resize(m.inlineBytes(int(level + 1)));
        }
        m.state.push_back(std::move(l));
    }
    // An uncompressed store's size is known now: its disk space is reserved before any voxel
    // is computed, so that a full disk says so at once instead of after minutes of work. (HDF5
    // truncates the file to what it holds when it closes it; a compressed store's size is
    // unknown, and a full disk stops it at the write that does not fit.)
    if (options.compression == StoreCompression::None) {
        uintmax_t bytes = 1 << 20;  // headers, attributes, chunk index
        for (const VolumeShape& s : m.levels) {
            const int64_t b = options.brickSize;
            auto bricks = [b](int64_t n) { return uintmax_t((n + b - 1) / b); };
            const auto chunk = [&](int64_t n) { return uintmax_t(std::min(b, n)); };
            bytes += bricks(s.inlines) * bricks(s.crosslines) * bricks(s.samples) *
                     chunk(s.inlines) * chunk(s.crosslines) * chunk(s.samples) * voxelBytes(type);
        }
        const int fd = ::open(m.temporary.c_str(), O_WRONLY | O_CLOEXEC);
        const int rc = fd < 0 ? errno : ::posix_fallocate(fd, 0, off_t(bytes));
        if (fd >= 0) ::close(fd);
        // Some file systems cannot allocate ahead; the writes then report a full disk instead.
        if (rc != 0 && rc != EOPNOTSUPP && rc != EINVAL)
            throw Error(m.path.string(), "cannot reserve the " + std::to_string(bytes >> 20) +
                                             " MiB its voxels need: " + std::strerror(rc));
    }
}

Hdf5StoreWriter::~Hdf5StoreWriter() {
    if (impl_->committed) return;
    impl_->state.clear();
    impl_->file.reset();
    std::error_code ignored;
    fs::remove(impl_->temporary, ignored);
}

void Hdf5StoreWriter::appendInlines(const std::byte* voxels, int64_t count) {
    Impl& m = *impl_;
    if (m.finished) throw Error(m.path.string(), "store already finished");
    if (count < 0 || m.appended + count > m.shape.inlines)
        throw Error(m.path.string(), "more inlines than the volume has");
    const std::size_t bytes = m.inlineBytes(0);
    for (int64_t i = 0; i < count; ++i) {
        m.appendInline(0, voxels + static_cast<std::size_t>(i) * bytes);
        ++m.appended;
    }
}

int64_t Hdf5StoreWriter::inlinesWritten() const {
    return impl_->appended;
}

std::size_t Hdf5StoreWriter::bufferedBytes() const {
    std::size_t bytes = 0;
    for (const auto& l : impl_->state)
        bytes += l.layer.capacity() + l.unpaired.capacity() + l.coarse.capacity();
    return bytes;
}

void Hdf5StoreWriter::finish() {
    Impl& m = *impl_;
    if (m.finished) return;
    if (m.appended != m.shape.inlines)
        throw Error(m.path.string(), "store incomplete: " + std::to_string(m.appended) + " of " +
                                         std::to_string(m.shape.inlines) + " inlines");
    for (std::size_t level = 0; level < m.state.size(); ++level) {
        Impl::Level& l = m.state[level];
        if (l.hasUnpaired) {  // an odd count: the last coarse inline averages one fine inline
            const VolumeShape& s = m.levels[level];
            downsampleInlines(m.type, l.unpaired.data(), nullptr, s.crosslines, s.samples,
                              l.coarse.data());
            l.hasUnpaired = false;
            m.appendInline(int(level + 1), l.coarse.data());
        }
        m.flush(int(level));
    }
    for (std::size_t level = 0; level < m.state.size(); ++level)
        if (m.state[level].written != m.levels[level].inlines)
            throw Error(m.path.string(), "level " + std::to_string(level) + " incomplete");
    // The buffers are no longer needed. (Assigning {} would keep their capacity: the statistics'
    // second pass then held a second brick layer.)
    for (auto& l : m.state) {
        std::vector<std::byte>().swap(l.layer);
        std::vector<std::byte>().swap(l.unpaired);
        std::vector<std::byte>().swap(l.coarse);
    }
    m.finished = true;
}

void Hdf5StoreWriter::readInlines(int64_t first, int64_t count, std::byte* out) const {
    const Impl& m = *impl_;
    if (!m.finished) throw Error(m.path.string(), "store not finished");
    const VoxelBox box{{first, 0, 0}, {count, m.shape.crosslines, m.shape.samples}};
    const hid_t data = m.state[0].data.get();
    Handle fileSpace = selectBox(data, box, m.shape, m.path, 0);
    Handle memSpace = memorySpace(box, m.path);
    check(H5Dread(data, memoryType(m.type), memSpace.get(), fileSpace.get(), H5P_DEFAULT, out),
          m.path, "cannot read back level 0");
}

void Hdf5StoreWriter::commit(const Survey& survey, const VolumeStatistics& statistics) {
    Impl& m = *impl_;
    finish();
    if (survey.inlines.count() != m.shape.inlines ||
        survey.crosslines.count() != m.shape.crosslines || survey.z.count != m.shape.samples)
        throw Error(m.path.string(), "survey geometry does not match the volume's shape");
    const hid_t root = m.file.get();
    writeString(root, "format", kFormatName, m.path);
    writeInteger(root, "version", kFormatVersion, m.path);
    writeString(root, "voxel_type", m.type == VoxelType::Float32 ? "float32" : "uint8", m.path);
    writeIntegers(root, "shape", {m.shape.inlines, m.shape.crosslines, m.shape.samples}, m.path);
    writeString(root, "axes", "inline,crossline,sample", m.path);
    writeInteger(root, "level_count", int64_t(m.levels.size()), m.path);
    writeInteger(root, "brick_size", m.options.brickSize, m.path);
    writeString(root, "compression", toString(m.options.compression), m.path);
    writeDouble(root, "value_offset", m.mapping.offset, m.path);
    writeDouble(root, "value_scale", m.mapping.scale, m.path);
    writeSurveyAttributes(root, survey, m.path);
    writeStatistics(root, statistics, m.path);
    check(H5Fflush(root, H5F_SCOPE_GLOBAL), m.path, "cannot write the volume store (disk full?)");
    m.state.clear();
    if (H5Fclose(m.file.release()) < 0)
        throw Error(m.path.string(), "cannot write the volume store: " + hdf5Message());
    const int fd = ::open(m.temporary.c_str(), O_RDONLY | O_CLOEXEC);
    const bool synced = fd >= 0 && ::fsync(fd) == 0;
    if (fd >= 0) ::close(fd);
    if (!synced) throw Error(m.path.string(), "cannot flush the volume store to disk");
    std::error_code ec;
    fs::rename(m.temporary, m.path, ec);
    if (ec)
        throw Error(m.path.string(), "cannot move the volume store into place: " + ec.message());
    m.committed = true;
}

void writeXdmfSidecar(const VolumeStore& store, const fs::path& sidecar) {
    const StoreLayout& layout = store.layout();
    const bool isFloat = layout.type == VoxelType::Float32;
    std::string xml =
        "<?xml version=\"1.0\" ?>\n"
        "<!-- Written by Penumbra: the levels of detail of " +
        store.path().filename().string() +
        " (docs/formats.md), in voxel-index coordinates: inline, crossline, sample. -->\n"
        "<Xdmf Version=\"3.0\">\n  <Domain>\n";
    if (!isFloat) {
        char mapping[160];
        std::snprintf(mapping, sizeof mapping, "amplitude = %.17g + %.17g * code",
                      layout.mapping.offset, layout.mapping.scale);
        xml += "    <Information Name=\"value_mapping\" Value=\"" + std::string(mapping) + "\"/>\n";
    }
    for (std::size_t level = 0; level < layout.levels.size(); ++level) {
        const VolumeShape& s = layout.levels[level];
        const std::string dims = std::to_string(s.inlines) + " " + std::to_string(s.crosslines) +
                                 " " + std::to_string(s.samples);
        const double spacing = double(int64_t(1) << level);
        const double origin = (spacing - 1.0) / 2.0;  // a coarse voxel's centre in level 0
        char geometry[256];
        std::snprintf(geometry, sizeof geometry,
                      "        <DataItem Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" "
                      "Format=\"XML\">%g %g %g</DataItem>\n"
                      "        <DataItem Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" "
                      "Format=\"XML\">%g %g %g</DataItem>\n",
                      origin, origin, origin, spacing, spacing, spacing);
        xml += "    <Grid Name=\"level " + std::to_string(level) +
               "\" GridType=\"Uniform\">\n"
               "      <Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"" +
               dims +
               "\"/>\n"
               "      <Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n" +
               geometry +
               "      </Geometry>\n"
               "      <Attribute Name=\"" +
               (isFloat ? "amplitude" : "code") +
               "\" AttributeType=\"Scalar\" Center=\"Node\">\n"
               "        <DataItem Dimensions=\"" +
               dims + "\" NumberType=\"" + (isFloat ? "Float" : "UChar") + "\" Precision=\"" +
               (isFloat ? "4" : "1") + "\" Format=\"HDF\">" + store.path().filename().string() +
               ":/levels/" + std::to_string(level) +
               "</DataItem>\n      </Attribute>\n    </Grid>\n";
    }
    xml += "  </Domain>\n</Xdmf>\n";
    writeFileAtomically(sidecar, xml);
}

}  // namespace penumbra
