#include "penumbra/scene/DemoSurvey.h"

#include <QStandardPaths>

#include <cstdlib>

#include "penumbra/core/Error.h"
#include "penumbra/seismic/Dataset.h"
#include "penumbra/synthetic/Synthetic.h"

namespace penumbra {

int demoEdge(int requested) {
    if (requested > 0) return requested;
    const char* env = std::getenv("PENUMBRA_DEMO_SIZE");
    const int fromEnv = env ? std::atoi(env) : 0;
    return fromEnv > 0 ? fromEnv : 256;
}

std::filesystem::path demoSurveyFolder(int edge) {
    const QString base = QStandardPaths::writableLocation(QStandardPaths::AppDataLocation);
    return std::filesystem::path(base.toStdString()) / ("demo-v1-" + std::to_string(edge));
}

std::filesystem::path ensureDemoSurvey(int edge, const ProgressCallback& progress) {
    edge = demoEdge(edge);
    const std::filesystem::path folder = demoSurveyFolder(edge);
    try {
        openDataset(folder);
        return folder;  // generated on an earlier start
    } catch (const Error&) {
        // missing or damaged: generate it below
    }
    SyntheticSpec spec;
    spec.shape = {edge, edge, edge};
    spec.seed = 1;
    SyntheticOutput output;
    output.existing = ExistingDataset::Replace;  // a damaged or incomplete earlier one
    writeSyntheticDataset(SyntheticModel(spec), folder, output, progress);
    return folder;
}

}  // namespace penumbra
