#pragma once

#include "penumbra/data/Export.h"

#include <filesystem>

#include "penumbra/core/Progress.h"

namespace penumbra {

// The built-in demo survey: the synthetic survey of seed 1, `edge`³ samples, float32, generated
// once into the user's data folder (QStandardPaths::AppDataLocation) and reused on later starts.
// edge ≤ 0 means 256, or PENUMBRA_DEMO_SIZE when set (quick tests use small ones).
PENUMBRA_DATA_EXPORT int demoEdge(int requested = 0);
PENUMBRA_DATA_EXPORT std::filesystem::path demoSurveyFolder(int edge);
// Returns the dataset folder, generating it first if it is missing or damaged.
PENUMBRA_DATA_EXPORT std::filesystem::path ensureDemoSurvey(int edge,
                                                            const ProgressCallback& progress = {});

}  // namespace penumbra
