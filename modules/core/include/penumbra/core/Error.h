#pragma once

#include "penumbra/data/Export.h"

#include <stdexcept>
#include <string>

namespace penumbra {

// An error a user can act on. When a file is involved the message names it first:
// "<path>: <problem>", so that CLI and UI can show one readable line.
class PENUMBRA_DATA_EXPORT Error : public std::runtime_error {
  public:
    explicit Error(const std::string& problem) : std::runtime_error(problem), problem_(problem) {}
    Error(const std::string& path, const std::string& problem)
        : std::runtime_error(path.empty() ? problem : path + ": " + problem),
          path_(path),
          problem_(problem) {}

    const std::string& path() const { return path_; }
    const std::string& problem() const { return problem_; }

  private:
    std::string path_;
    std::string problem_;
};

// Thrown when a long operation was cancelled through its progress callback.
class PENUMBRA_DATA_EXPORT Cancelled : public Error {
  public:
    Cancelled() : Error("cancelled") {}
};

}  // namespace penumbra
