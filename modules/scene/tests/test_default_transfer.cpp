// The default transfer function follows what the volume holds: seismic amplitudes get the
// symmetric seismic preset; a semblance attribute dataset (its attribute.json) gets "coherence"
// over [0, 1]; an unreadable record falls back to the seismic default.
#include <gtest/gtest.h>

#include <fstream>

#include "TestSupport.h"
#include "penumbra/scene/RenderScene.h"
#include "penumbra/synthetic/Synthetic.h"

using namespace penumbra;
namespace fs = std::filesystem;

TEST(DefaultTransfer, FollowsTheAttributeTheDatasetHolds) {
    const fs::path dir = test::scratchDir();
    SyntheticSpec spec;
    spec.shape = {8, 8, 32};
    writeSyntheticDataset(SyntheticModel(spec), dir / "d");
    Dataset d = openDataset(dir / "d");
    const TransferFunction seismic = defaultTransferFunction(d.info.statistics);
    EXPECT_EQ(defaultTransferFunction(d), seismic);
    // The record of an attribute dataset (not part of this one's manifest: read as it is).
    d.folder = dir / "attribute";
    fs::create_directories(d.folder);
    std::ofstream(d.folder / kAttributeFileName) << R"({"kind": "semblance", "window": 5})";
    const TransferFunction coherence = defaultTransferFunction(d);
    EXPECT_EQ(coherence.name, "coherence");
    EXPECT_EQ(coherence.valueMin, 0.0);
    EXPECT_EQ(coherence.valueMax, 1.0);
    EXPECT_GT(coherence.evaluate(0.1)[3], 0.5f);                        // discontinuities opaque
    EXPECT_EQ(coherence.evaluate(1.0)[3], 0.0f);                        // coherent rest clear
    EXPECT_LT(coherence.evaluate(0.0)[0], coherence.evaluate(0.9)[0]);  // black to white
    std::ofstream(d.folder / kAttributeFileName) << R"({"kind": "envelope"})";
    EXPECT_EQ(defaultTransferFunction(d), seismic);
    std::ofstream(d.folder / kAttributeFileName) << "{ damaged";
    EXPECT_EQ(defaultTransferFunction(d), seismic);
}
