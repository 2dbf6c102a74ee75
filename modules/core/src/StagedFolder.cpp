#include "penumbra/core/StagedFolder.h"

#include <fcntl.h>
#include <stdio.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "penumbra/core/AtomicFile.h"
#include "penumbra/core/Error.h"
#include "penumbra/core/FileChecks.h"

namespace penumbra {
namespace fs = std::filesystem;

namespace {

enum class Kind { Staging, Replaced };

std::string prefix(const fs::path& target, Kind kind) {
    return "." + target.filename().string() + (kind == Kind::Staging ? ".staging-" : ".replaced-") +
           hostName() + "-";
}

fs::path siblingFor(const fs::path& target, Kind kind) {
    std::random_device entropy;
    std::ostringstream name;
    name << prefix(target, kind) << ::getpid() << "-" << std::hex << entropy();
    return target.parent_path() / name.str();
}

// The PID in "<prefix><pid>-<random>", or 0 when the name is not one of ours.
int64_t pidOf(const std::string& name, const std::string& prefixText) {
    if (name.rfind(prefixText, 0) != 0) return 0;
    const std::string rest = name.substr(prefixText.size());
    const auto dash = rest.find('-');
    if (dash == std::string::npos || dash == 0) return 0;
    int64_t pid = 0;
    for (std::size_t i = 0; i < dash; ++i) {
        if (rest[i] < '0' || rest[i] > '9' || pid > INT32_MAX) return 0;
        pid = pid * 10 + (rest[i] - '0');
    }
    return pid;
}

bool renameWithFlags(const fs::path& from, const fs::path& to, unsigned flags, int& error) {
    if (::renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), flags) == 0) return true;
    error = errno;
    return false;
}

fs::path normalisedTarget(fs::path target) {
    target = target.lexically_normal();
    if (target.filename().empty()) target = target.parent_path();  // "out/" names "out"
    if (target.parent_path().empty()) target = fs::path(".") / target;
    return target;
}

}  // namespace

StagedFolder::StagedFolder(fs::path target) : target_(normalisedTarget(std::move(target))) {
    std::error_code ec;
    fs::create_directories(target_.parent_path(), ec);
    if (ec) throw Error(target_.parent_path().string(), "cannot create folder: " + ec.message());
    cleanUpStagedFolders(target_);
    staging_ = siblingFor(target_, Kind::Staging);
    if (!fs::create_directory(staging_, ec) || ec)
        throw Error(target_.string(), "cannot create a folder beside it: " +
                                          (ec ? ec.message() : std::string("name taken")));
}

StagedFolder::~StagedFolder() {
    if (committed_) return;
    std::error_code ignored;
    fs::remove_all(staging_, ignored);
}

void StagedFolder::commit(const Observer& observer) {
    if (committed_) return;
    auto report = [&](Step step) {
        if (observer) observer(step);
    };
    syncDirectory(staging_);
    report(Step::Synced);
    const std::string name = target_.string();
    std::error_code ec;
    const bool targetExists = fs::exists(fs::symlink_status(target_, ec));
    if (targetExists && !fs::is_directory(fs::symlink_status(target_, ec)))
        throw Error(name, "exists and is not a folder; not replaced");
    int error = 0;
    bool fallback = false;
    if (targetExists) {
        if (!renameWithFlags(staging_, target_, RENAME_EXCHANGE, error)) {
            if (error != EINVAL && error != ENOSYS)
                throw Error(name,
                            std::string("cannot replace the folder: ") + std::strerror(error));
            fallback = true;
        }
    } else if (!renameWithFlags(staging_, target_, RENAME_NOREPLACE, error)) {
        if (error == EEXIST)  // appeared meanwhile (another writer): exchange with it instead
            return commit(observer);
        if (error != EINVAL && error != ENOSYS)
            throw Error(name,
                        std::string("cannot move the folder into place: ") + std::strerror(error));
        if (::rename(staging_.c_str(), target_.c_str()) != 0)
            throw Error(name,
                        std::string("cannot move the folder into place: ") + std::strerror(errno));
    }
    if (fallback) {
        // No atomic exchange here: the old folder goes aside first, and cleanUpStagedFolders()
        // restores it if the process dies before the new one is in place.
        const fs::path aside = siblingFor(target_, Kind::Replaced);
        if (::rename(target_.c_str(), aside.c_str()) != 0)
            throw Error(name,
                        std::string("cannot move the old folder aside: ") + std::strerror(errno));
        if (::rename(staging_.c_str(), target_.c_str()) != 0) {
            const int moveError = errno;
            ::rename(aside.c_str(), target_.c_str());
            throw Error(name, std::string("cannot move the folder into place: ") +
                                  std::strerror(moveError));
        }
        staging_ = aside;  // what is left to remove: the old folder
    }
    committed_ = true;
    syncDirectory(target_.parent_path());
    report(Step::Swapped);
    // After the exchange the staging name holds the old folder.
    if (targetExists) fs::remove_all(staging_, ec);
    report(Step::OldRemoved);
}

void cleanUpStagedFolders(const fs::path& targetPath) {
    const fs::path target = normalisedTarget(targetPath);
    const std::string staging = prefix(target, Kind::Staging);
    const std::string replaced = prefix(target, Kind::Replaced);
    std::vector<fs::path> leftovers;  // collected first: the loop below removes entries
    std::error_code ec;
    for (fs::directory_iterator it(target.parent_path(), ec), end; !ec && it != end;
         it.increment(ec)) {
        const std::string name = it->path().filename().string();
        const int64_t pid = std::max(pidOf(name, staging), pidOf(name, replaced));
        if (pid && !processRunning(pid)) leftovers.push_back(it->path());
    }
    for (const fs::path& leftover : leftovers) {
        std::error_code ignored;
        if (pidOf(leftover.filename().string(), replaced) &&
            !fs::exists(fs::symlink_status(target, ignored)) &&
            ::rename(leftover.c_str(), target.c_str()) == 0)
            continue;  // the old folder of a fallback swap killed half-way: put back
        fs::remove_all(leftover, ignored);
    }
}

}  // namespace penumbra
