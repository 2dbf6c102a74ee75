#include "penumbra/volume/VolumeFile.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <bit>
#include <cerrno>
#include <cstddef>
#include <cstring>
#include <limits>

#include "penumbra/core/AtomicFile.h"
#include "penumbra/core/Error.h"
#include "penumbra/core/FileChecks.h"

namespace penumbra {
namespace {

constexpr char kMagic[8] = {'P', 'N', 'B', 'R', 'V', 'O', 'L', '1'};
constexpr uint32_t kVersion = 1;
constexpr uint64_t kHeaderBytes = 64 * 1024;
constexpr uint64_t kHistogramOffset = 512;
constexpr uint32_t kMaxBins = (kHeaderBytes - kHistogramOffset) / sizeof(uint64_t);

// On-disk header, little-endian (the only byte order Penumbra runs on; checked below).
struct FileHeader {
    char magic[8];
    uint32_t version;
    uint32_t headerBytes;
    uint32_t voxelType;
    uint32_t histogramBins;
    int64_t inlines;
    int64_t crosslines;
    int64_t samples;
    double mapOffset;
    double mapScale;
    uint64_t dataOffset;
    uint64_t dataBytes;
    double min;
    double max;
    double mean;
    double rms;
    uint64_t count;
    uint64_t checksum;  // FNV-1a over the whole header with this field zeroed
};
static_assert(sizeof(FileHeader) <= kHistogramOffset);
static_assert(std::endian::native == std::endian::little, "the .pvol format is little-endian");

uint64_t fnv1a(const unsigned char* bytes, std::size_t n) {
    uint64_t hash = 1469598103934665603ull;
    for (std::size_t i = 0; i < n; ++i) {
        hash ^= bytes[i];
        hash *= 1099511628211ull;
    }
    return hash;
}

std::vector<unsigned char> encodeHeader(const VolumeShape& shape, VoxelType type,
                                        ValueMapping mapping, const VolumeStatistics& stats) {
    std::vector<unsigned char> block(kHeaderBytes, 0);
    FileHeader h{};
    std::memcpy(h.magic, kMagic, sizeof kMagic);
    h.version = kVersion;
    h.headerBytes = kHeaderBytes;
    h.voxelType = static_cast<uint32_t>(type);
    const auto bins = std::min<std::size_t>(stats.histogram.size(), kMaxBins);
    h.histogramBins = static_cast<uint32_t>(bins);
    h.inlines = shape.inlines;
    h.crosslines = shape.crosslines;
    h.samples = shape.samples;
    h.mapOffset = mapping.offset;
    h.mapScale = mapping.scale;
    h.dataOffset = kHeaderBytes;
    h.dataBytes = static_cast<uint64_t>(shape.voxelCount()) * voxelBytes(type);
    h.min = stats.min;
    h.max = stats.max;
    h.mean = stats.mean;
    h.rms = stats.rms;
    h.count = stats.count;
    std::memcpy(block.data(), &h, sizeof h);
    std::memcpy(block.data() + kHistogramOffset, stats.histogram.data(), bins * sizeof(uint64_t));
    const uint64_t checksum = fnv1a(block.data(), block.size());
    std::memcpy(block.data() + offsetof(FileHeader, checksum), &checksum, sizeof checksum);
    return block;
}

std::string errnoText() {
    return std::strerror(errno);
}

class FileDescriptor {
  public:
    explicit FileDescriptor(int fd) : fd_(fd) {}
    ~FileDescriptor() {
        if (fd_ >= 0) ::close(fd_);
    }
    FileDescriptor(const FileDescriptor&) = delete;
    FileDescriptor& operator=(const FileDescriptor&) = delete;
    int get() const { return fd_; }

  private:
    int fd_;
};

VolumeFileInfo decodeHeader(const std::string& path, int fd) {
    struct stat st {};
    if (::fstat(fd, &st) != 0) throw Error(path, "cannot stat: " + errnoText());
    const auto fileBytes = static_cast<uint64_t>(st.st_size);
    if (fileBytes < kHeaderBytes) {
        if (fileBytes >= sizeof kMagic) {
            char magic[8];
            if (::pread(fd, magic, sizeof magic, 0) == sizeof magic &&
                std::memcmp(magic, kMagic, sizeof kMagic) != 0)
                throw Error(path, "not a Penumbra volume file (bad magic)");
        }
        throw Error(path, "truncated volume file: " + std::to_string(fileBytes) +
                              " bytes, the header alone needs " + std::to_string(kHeaderBytes));
    }
    std::vector<unsigned char> block(kHeaderBytes);
    if (::pread(fd, block.data(), block.size(), 0) != static_cast<ssize_t>(block.size()))
        throw Error(path, "cannot read volume header: " + errnoText());
    FileHeader h{};
    std::memcpy(&h, block.data(), sizeof h);
    if (std::memcmp(h.magic, kMagic, sizeof kMagic) != 0)
        throw Error(path, "not a Penumbra volume file (bad magic)");
    if (h.version != kVersion)
        throw Error(path, "unsupported volume file version " + std::to_string(h.version) +
                              " (this Penumbra reads version " + std::to_string(kVersion) + ")");
    const uint64_t stored = h.checksum;
    std::memset(block.data() + offsetof(FileHeader, checksum), 0, sizeof(uint64_t));
    if (fnv1a(block.data(), block.size()) != stored)
        throw Error(path, "corrupt volume header (checksum mismatch)");
    if (h.voxelType != static_cast<uint32_t>(VoxelType::UInt8) &&
        h.voxelType != static_cast<uint32_t>(VoxelType::Float32))
        throw Error(path, "unknown voxel type " + std::to_string(h.voxelType));
    constexpr int64_t kAxisLimit = int64_t{1} << 24;
    if (h.inlines <= 0 || h.crosslines <= 0 || h.samples <= 0 || h.inlines > kAxisLimit ||
        h.crosslines > kAxisLimit || h.samples > kAxisLimit)
        throw Error(path, "invalid volume shape in header");
    VolumeFileInfo info;
    info.shape = {h.inlines, h.crosslines, h.samples};
    info.type = static_cast<VoxelType>(h.voxelType);
    const uint64_t expected =
        static_cast<uint64_t>(info.shape.voxelCount()) * voxelBytes(info.type);
    if (h.dataBytes != expected || h.dataOffset != kHeaderBytes || h.histogramBins > kMaxBins)
        throw Error(path, "inconsistent volume header");
    if (fileBytes < h.dataOffset + h.dataBytes)
        throw Error(path, "truncated volume file: " + std::to_string(fileBytes) +
                              " bytes, expected " + std::to_string(h.dataOffset + h.dataBytes));
    info.mapping = {h.mapOffset, h.mapScale};
    info.dataOffset = h.dataOffset;
    info.statistics.min = h.min;
    info.statistics.max = h.max;
    info.statistics.mean = h.mean;
    info.statistics.rms = h.rms;
    info.statistics.count = h.count;
    info.statistics.histogram.resize(h.histogramBins);
    std::memcpy(info.statistics.histogram.data(), block.data() + kHistogramOffset,
                h.histogramBins * sizeof(uint64_t));
    return info;
}

class MappedStorage final : public VoxelStorage {
  public:
    MappedStorage(void* base, std::size_t mappedBytes, std::size_t offset, bool writable)
        : base_(base), mappedBytes_(mappedBytes), offset_(offset), writable_(writable) {}
    ~MappedStorage() override { ::munmap(base_, mappedBytes_); }
    const std::byte* data() const override {
        return static_cast<const std::byte*>(base_) + offset_;
    }
    std::byte* mutableData() override {
        return writable_ ? static_cast<std::byte*>(base_) + offset_ : nullptr;
    }
    std::size_t size() const override { return mappedBytes_ - offset_; }
    void sync() const { ::msync(base_, mappedBytes_, MS_SYNC); }

  private:
    void* base_;
    std::size_t mappedBytes_;
    std::size_t offset_;
    bool writable_;
};

}  // namespace

VolumeFileInfo readVolumeInfo(const std::filesystem::path& path) {
    FileDescriptor fd(openRegularFileForReading(path));
    return decodeHeader(path.string(), fd.get());
}

Volume openVolume(const std::filesystem::path& path, VolumeFileInfo* infoOut) {
    FileDescriptor fd(openRegularFileForReading(path));
    VolumeFileInfo info = decodeHeader(path.string(), fd.get());
    const std::size_t mapped = info.dataOffset + info.shape.voxelCount() * voxelBytes(info.type);
    void* base = ::mmap(nullptr, mapped, PROT_READ, MAP_SHARED, fd.get(), 0);
    if (base == MAP_FAILED) throw Error(path.string(), "cannot memory-map volume: " + errnoText());
    auto storage = std::make_shared<MappedStorage>(base, mapped, info.dataOffset, false);
    Volume volume(info.shape, info.type, std::move(storage), info.mapping);
    if (infoOut) *infoOut = std::move(info);
    return volume;
}

void writeVolume(const std::filesystem::path& path, const Volume& volume,
                 const VolumeStatistics* statistics) {
    if (volume.empty()) throw Error(path.string(), "cannot write an empty volume");
    const VolumeStatistics computed = statistics ? VolumeStatistics{} : computeStatistics(volume);
    const VolumeStatistics& stats = statistics ? *statistics : computed;
    AtomicFileWriter writer(path);
    writer.reserve(kHeaderBytes + volume.byteSize());
    const auto header = encodeHeader(volume.shape(), volume.type(), volume.mapping(), stats);
    writer.write(header.data(), header.size());
    writer.write(volume.data(), volume.byteSize());
    writer.commit();
}

struct VolumeFileWriter::Impl {
    std::filesystem::path target;
    std::filesystem::path temporary;
    int fd = -1;
    std::shared_ptr<MappedStorage> storage;
    bool committed = false;
};

VolumeFileWriter::VolumeFileWriter(std::filesystem::path path, VolumeShape shape, VoxelType type,
                                   ValueMapping mapping)
    : impl_(std::make_unique<Impl>()) {
    if (shape.inlines <= 0 || shape.crosslines <= 0 || shape.samples <= 0)
        throw Error(path.string(), "volume shape must be positive in every axis");
    impl_->target = path;
    impl_->temporary = temporaryPathFor(path, "partial");
    impl_->fd = ::open(impl_->temporary.c_str(), O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (impl_->fd < 0) throw Error(path.string(), "cannot create file: " + errnoText());
    const std::size_t bytes =
        kHeaderBytes + static_cast<std::size_t>(shape.voxelCount()) * voxelBytes(type);
    int rc = ::posix_fallocate(impl_->fd, 0, static_cast<off_t>(bytes));
    if (rc == EOPNOTSUPP || rc == EINVAL)
        rc = ::ftruncate(impl_->fd, static_cast<off_t>(bytes)) == 0 ? 0 : errno;
    if (rc != 0) {
        ::close(impl_->fd);
        ::unlink(impl_->temporary.c_str());
        throw Error(path.string(),
                    "cannot reserve " + std::to_string(bytes) + " bytes: " + std::strerror(rc));
    }
    void* base = ::mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_SHARED, impl_->fd, 0);
    if (base == MAP_FAILED) {
        ::close(impl_->fd);
        ::unlink(impl_->temporary.c_str());
        throw Error(path.string(), "cannot memory-map for writing: " + errnoText());
    }
    impl_->storage = std::make_shared<MappedStorage>(base, bytes, kHeaderBytes, true);
    volume_ = Volume(shape, type, impl_->storage, mapping);
}

VolumeFileWriter::~VolumeFileWriter() {
    volume_ = Volume();
    impl_->storage.reset();
    if (impl_->fd >= 0) ::close(impl_->fd);
    if (!impl_->committed) ::unlink(impl_->temporary.c_str());
}

void VolumeFileWriter::commit(const ProgressCallback& progress) {
    if (impl_->committed) return;
    if (!reportProgress(progress, 0.0)) throw Cancelled();
    const VolumeStatistics stats = computeStatistics(volume_);
    if (!reportProgress(progress, 0.5)) throw Cancelled();
    const auto header = encodeHeader(volume_.shape(), volume_.type(), volume_.mapping(), stats);
    const std::string path = impl_->target.string();
    if (::pwrite(impl_->fd, header.data(), header.size(), 0) != static_cast<ssize_t>(header.size()))
        throw Error(path, "cannot write volume header: " + errnoText());
    impl_->storage->sync();
    if (::fsync(impl_->fd) != 0) throw Error(path, "cannot flush to disk: " + errnoText());
    if (::rename(impl_->temporary.c_str(), impl_->target.c_str()) != 0)
        throw Error(path, "cannot move volume into place: " + errnoText());
    impl_->committed = true;
    syncDirectory(impl_->target.parent_path().empty() ? std::filesystem::path(".")
                                                      : impl_->target.parent_path());
    reportProgress(progress, 1.0);
}

}  // namespace penumbra
