#include "penumbra/store/BrickCache.h"

#include <algorithm>
#include <condition_variable>
#include <cstring>
#include <list>
#include <map>

#include "penumbra/core/Error.h"

namespace penumbra {

namespace {
auto ordered(const BrickKey& k) {
    return std::tie(k.level, k.index[0], k.index[1], k.index[2]);
}
struct KeyLess {
    bool operator()(const BrickKey& a, const BrickKey& b) const { return ordered(a) < ordered(b); }
};
}  // namespace

struct BrickCache::State {
    mutable std::mutex mutex;
    std::condition_variable loaded;  // a brick another thread was reading has arrived (or failed)
    std::list<BrickKey> recency;     // most recently used first
    struct Entry {
        std::shared_ptr<const Brick> brick;  // null while a thread reads it
        std::list<BrickKey>::iterator position;
    };
    std::map<BrickKey, Entry, KeyLess> entries;
    Counters counters;
};

BrickCache::BrickCache(std::shared_ptr<const VolumeStore> store, std::size_t budgetBytes)
    : store_(std::move(store)), budget_(budgetBytes), state_(std::make_unique<State>()) {
    if (!store_) throw Error("brick cache: no store");
}

BrickCache::~BrickCache() = default;

std::array<int64_t, 3> BrickCache::brickCounts(int level) const {
    const auto& levels = layout().levels;
    if (level < 0 || level >= static_cast<int>(levels.size()))
        throw Error(path().string(), "has no level " + std::to_string(level));
    const VolumeShape s = levels[static_cast<std::size_t>(level)];
    const int64_t b = layout().brickSize;
    return {(s.inlines + b - 1) / b, (s.crosslines + b - 1) / b, (s.samples + b - 1) / b};
}

std::shared_ptr<const Brick> BrickCache::resident(const BrickKey& key) const {
    std::lock_guard lock(state_->mutex);
    const auto it = state_->entries.find(key);
    if (it == state_->entries.end() || !it->second.brick) return nullptr;
    state_->recency.splice(state_->recency.begin(), state_->recency, it->second.position);
    return it->second.brick;
}

std::shared_ptr<const Brick> BrickCache::brick(const BrickKey& key) const {
    const auto counts = brickCounts(key.level);
    for (int a = 0; a < 3; ++a)
        if (key.index[a] < 0 || key.index[a] >= counts[a])
            throw Error(path().string(), "brick outside level " + std::to_string(key.level));
    State& s = *state_;
    std::unique_lock lock(s.mutex);
    for (;;) {
        const auto it = s.entries.find(key);
        if (it == s.entries.end()) break;
        if (it->second.brick) {
            ++s.counters.hits;
            s.recency.splice(s.recency.begin(), s.recency, it->second.position);
            return it->second.brick;
        }
        s.loaded.wait(lock);  // another thread is reading it
    }
    ++s.counters.misses;
    s.recency.push_front(key);
    s.entries.emplace(key, State::Entry{nullptr, s.recency.begin()});
    lock.unlock();

    auto brick = std::make_shared<Brick>();
    const VolumeShape shape = layout().levels[static_cast<std::size_t>(key.level)];
    const std::array<int64_t, 3> dims{shape.inlines, shape.crosslines, shape.samples};
    const int64_t b = layout().brickSize;
    for (int a = 0; a < 3; ++a) {
        brick->box.begin[a] = key.index[a] * b;
        brick->box.size[a] = std::min(b, dims[a] - brick->box.begin[a]);
    }
    try {
        brick->voxels.resize(static_cast<std::size_t>(brick->box.voxelCount()) *
                             voxelBytes(layout().type));
        store_->read(key.level, brick->box, brick->voxels.data());
    } catch (...) {
        lock.lock();
        const auto it = s.entries.find(key);
        s.recency.erase(it->second.position);
        s.entries.erase(it);
        s.loaded.notify_all();
        throw;
    }

    lock.lock();
    auto& entry = s.entries.find(key)->second;
    entry.brick = brick;
    s.counters.residentBytes += brick->voxels.size();
    ++s.counters.residentBricks;
    // Evict from the least recently used end: never the brick just read (the caller gets it even
    // when it alone exceeds the budget) nor one that another thread is still reading.
    for (auto it = s.recency.end();
         it != s.recency.begin() && s.counters.residentBytes > budget_;) {
        --it;
        if (*it == key) continue;
        const auto found = s.entries.find(*it);
        if (!found->second.brick) continue;
        s.counters.residentBytes -= found->second.brick->voxels.size();
        --s.counters.residentBricks;
        ++s.counters.evictions;
        s.entries.erase(found);
        it = s.recency.erase(it);
    }
    if (s.counters.residentBytes > budget_) {  // the new brick alone is over the budget
        s.counters.residentBytes -= brick->voxels.size();
        --s.counters.residentBricks;
        ++s.counters.evictions;
        s.recency.erase(entry.position);
        s.entries.erase(key);
    }
    s.loaded.notify_all();
    return brick;
}

void BrickCache::read(int level, const VoxelBox& box, std::byte* out) const {
    const auto counts = brickCounts(level);
    const VolumeShape shape = layout().levels[static_cast<std::size_t>(level)];
    const std::array<int64_t, 3> dims{shape.inlines, shape.crosslines, shape.samples};
    for (int a = 0; a < 3; ++a)
        if (box.begin[a] < 0 || box.size[a] < 0 || box.begin[a] + box.size[a] > dims[a])
            throw Error(path().string(), "box outside level " + std::to_string(level));
    if (box.voxelCount() == 0) return;
    const int64_t b = layout().brickSize;
    const std::size_t bytes = voxelBytes(layout().type);
    std::array<int64_t, 3> first{}, last{};
    for (int a = 0; a < 3; ++a) {
        first[a] = box.begin[a] / b;
        last[a] = std::min(counts[a] - 1, (box.begin[a] + box.size[a] - 1) / b);
    }
    for (int64_t i = first[0]; i <= last[0]; ++i)
        for (int64_t j = first[1]; j <= last[1]; ++j)
            for (int64_t k = first[2]; k <= last[2]; ++k) {
                const auto brick = this->brick({level, {i, j, k}});
                const VoxelBox& bb = brick->box;
                // The overlap of the brick and the box, copied one sample run at a time.
                std::array<int64_t, 3> lo{}, hi{};
                for (int a = 0; a < 3; ++a) {
                    lo[a] = std::max(bb.begin[a], box.begin[a]);
                    hi[a] = std::min(bb.begin[a] + bb.size[a], box.begin[a] + box.size[a]);
                }
                const auto run = static_cast<std::size_t>(hi[2] - lo[2]) * bytes;
                for (int64_t il = lo[0]; il < hi[0]; ++il)
                    for (int64_t xl = lo[1]; xl < hi[1]; ++xl) {
                        const int64_t from =
                            ((il - bb.begin[0]) * bb.size[1] + (xl - bb.begin[1])) * bb.size[2] +
                            (lo[2] - bb.begin[2]);
                        const int64_t to =
                            ((il - box.begin[0]) * box.size[1] + (xl - box.begin[1])) *
                                box.size[2] +
                            (lo[2] - box.begin[2]);
                        std::memcpy(out + static_cast<std::size_t>(to) * bytes,
                                    brick->voxels.data() + static_cast<std::size_t>(from) * bytes,
                                    run);
                    }
            }
}

void BrickCache::forEachResident(
    const std::function<void(const BrickKey&, const std::shared_ptr<const Brick>&)>& visit) const {
    std::lock_guard lock(state_->mutex);
    for (const auto& [key, entry] : state_->entries)
        if (entry.brick) visit(key, entry.brick);
}

BrickCache::Counters BrickCache::counters() const {
    std::lock_guard lock(state_->mutex);
    return state_->counters;
}

}  // namespace penumbra
