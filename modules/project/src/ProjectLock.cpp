#include "penumbra/project/ProjectLock.h"

#include <fcntl.h>
#include <pwd.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "penumbra/core/AtomicFile.h"
#include "penumbra/core/Error.h"
#include "penumbra/project/Project.h"

namespace penumbra {
namespace fs = std::filesystem;

namespace {

std::string hostName() {
    char name[256] = {};
    if (::gethostname(name, sizeof name - 1) != 0) return "unknown-host";
    return name;
}

std::string userName() {
    if (const passwd* pw = ::getpwuid(::geteuid())) return pw->pw_name;
    return std::to_string(::geteuid());
}

// Field 22 of /proc/<pid>/stat: the process's start time in clock ticks after boot; 0 if unknown.
int64_t processStartTime(int64_t pid) {
    std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
    std::string stat;
    if (!std::getline(in, stat)) return 0;
    const auto close = stat.rfind(')');  // the command name may hold spaces and parentheses
    if (close == std::string::npos) return 0;
    std::istringstream fields(stat.substr(close + 2));
    std::string field;
    for (int i = 3; i <= 22 && fields >> field; ++i)
        if (i == 22) return std::atoll(field.c_str());
    return 0;
}

bool processAlive(int64_t pid, int64_t start) {
    if (pid <= 0) return false;
    if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) return false;
    if (start != 0) {
        const int64_t now = processStartTime(pid);
        if (now != 0 && now != start) return false;  // the PID was reused
    }
    return true;
}

std::string encode(const LockOwner& o) {
    return nlohmann::json{{"host", o.host},
                          {"user", o.user},
                          {"pid", o.pid},
                          {"process_start", o.processStart},
                          {"since", o.since}}
               .dump(2) +
           "\n";
}

std::optional<LockOwner> decode(const std::string& text) {
    try {
        const auto j = nlohmann::json::parse(text);
        LockOwner o;
        o.host = j.at("host").get<std::string>();
        o.user = j.value("user", std::string());
        if (!j.at("pid").is_number_integer()) return std::nullopt;
        o.pid = j.at("pid").get<int64_t>();
        if (j.contains("process_start") && j["process_start"].is_number_integer())
            o.processStart = j["process_start"].get<int64_t>();
        o.since = j.value("since", std::string());
        return o;
    } catch (...) {
        return std::nullopt;
    }
}

}  // namespace

std::string LockOwner::describe() const {
    return (user.empty() ? std::string() : user + "@") + host + " (process " + std::to_string(pid) +
           ")" + (since.empty() ? std::string() : " since " + since);
}

LockOwner currentProcessOwner() {
    LockOwner o;
    o.host = hostName();
    o.user = userName();
    o.pid = ::getpid();
    o.processStart = processStartTime(o.pid);
    const std::time_t now = std::time(nullptr);
    std::tm utc{};
    gmtime_r(&now, &utc);
    char text[32];
    std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
    o.since = text;
    return o;
}

std::optional<LockOwner> readProjectLock(const fs::path& manifest) {
    const fs::path path = lockPath(manifest);
    std::error_code ec;
    if (!fs::exists(path, ec)) return std::nullopt;
    std::string text;
    try {
        text = readTextFile(path);
    } catch (const Error&) {
        return std::nullopt;  // vanished meanwhile
    }
    auto owner = decode(text);
    if (!owner) {
        // A lock file that cannot be read was left by a crash while it was written: stale.
        LockOwner unknown;
        unknown.host = "unknown";
        unknown.stale = true;
        return unknown;
    }
    owner->stale = owner->host == hostName() && !processAlive(owner->pid, owner->processStart);
    return owner;
}

ProjectLock::~ProjectLock() {
    release();
}

ProjectLock::ProjectLock(ProjectLock&& other) noexcept : path_(std::move(other.path_)) {
    other.path_.clear();
}

ProjectLock& ProjectLock::operator=(ProjectLock&& other) noexcept {
    if (this != &other) {
        release();
        path_ = std::move(other.path_);
        other.path_.clear();
    }
    return *this;
}

void ProjectLock::release() {
    if (path_.empty()) return;
    // Only remove the file if it is still ours (a colleague may have broken a lock they thought
    // stale; then it is theirs now).
    const auto owner = decode([&] {
        try {
            return readTextFile(path_);
        } catch (const Error&) {
            return std::string();
        }
    }());
    if (owner && owner->pid == ::getpid() && owner->host == hostName()) {
        std::error_code ec;
        fs::remove(path_, ec);
    }
    path_.clear();
}

std::optional<LockOwner> ProjectLock::acquire(const fs::path& manifest, ProjectLock& lock) {
    lock.release();
    const fs::path path = lockPath(manifest);
    const LockOwner me = currentProcessOwner();
    const std::string content = encode(me);
    for (int attempt = 0; attempt < 3; ++attempt) {
        // Write the content aside, then link it into place: the lock appears complete or not at
        // all.
        const fs::path aside = path.string() + "." + std::to_string(me.pid) + ".tmp";
        writeFileAtomically(aside, content);
        const int linked = ::link(aside.c_str(), path.c_str());
        const int linkError = errno;
        std::error_code ec;
        fs::remove(aside, ec);
        if (linked == 0) {
            lock.path_ = path;
            return std::nullopt;
        }
        if (linkError != EEXIST)
            throw Error(path.string(),
                        std::string("cannot create the lock file: ") + std::strerror(linkError));
        const auto owner = readProjectLock(manifest);
        if (!owner) continue;  // released meanwhile: try again
        if (owner->host == me.host && owner->pid == me.pid) {
            lock.path_ = path;  // this process holds it already
            return std::nullopt;
        }
        if (!owner->stale) return owner;
        // Stale: remove it and try again. Two instances racing here both remove and re-link; the
        // link is exclusive, so only one wins.
        fs::remove(path, ec);
    }
    auto owner = readProjectLock(manifest);
    if (!owner) throw Error(path.string(), "cannot take the lock file");
    return owner;
}

}  // namespace penumbra
