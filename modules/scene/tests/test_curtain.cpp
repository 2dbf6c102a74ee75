// The active arbitrary line's curtain in the scene (issue "Beyond one volume and one horizon at a
// time" §3): one wall a segment in voxel coordinates, shown with the slice planes.
#include <gtest/gtest.h>

#include "TestSupport.h"
#include "penumbra/scene/RenderScene.h"
#include "penumbra/scene/SceneBuilder.h"
#include "penumbra/synthetic/Synthetic.h"

using namespace penumbra;
namespace fs = std::filesystem;

TEST(Curtain, WallsAreTheLinesSegmentsInVoxelCoordinates) {
    Survey s;
    s.inlines = {100, 140, 2};
    s.crosslines = {300, 380, 4};
    const ArbitraryLine line{"L", {{104, 308}, {104, 308}, {120, 340}, {130, 310}}};
    const auto walls = curtainWalls(s, line);
    ASSERT_EQ(walls.size(), 2u);          // the repeated node makes no wall
    EXPECT_FLOAT_EQ(walls[0].y0, 2.0f);   // XL 308: index (308 − 300) / 4
    EXPECT_FLOAT_EQ(walls[0].z0, 2.0f);   // IL 104: index (104 − 100) / 2
    EXPECT_FLOAT_EQ(walls[0].y1, 10.0f);  // XL 340
    EXPECT_FLOAT_EQ(walls[0].z1, 10.0f);  // IL 120
    EXPECT_FLOAT_EQ(walls[1].y1, 2.5f);   // XL 310
    EXPECT_FLOAT_EQ(walls[1].z1, 15.0f);  // IL 130
    ArbitraryLine zigzag{"Z", {}};
    for (int i = 0; i < 50; ++i) zigzag.nodes.push_back({100.0 + i % 2, 300.0 + 4 * i});
    EXPECT_EQ(curtainWalls(s, zigzag).size(), static_cast<std::size_t>(render::kMaxCurtainWalls));
}

TEST(Curtain, TheActiveLineIsShownWithTheSlicePlanes) {
    const fs::path dir = test::scratchDir();
    SyntheticSpec spec;
    spec.shape = {12, 10, 32};
    writeSyntheticDataset(SyntheticModel(spec), dir / "d");
    const Dataset d = openDataset(dir / "d");
    const TransferFunction tf = defaultTransferFunction(d);
    const Survey& s = d.survey;
    const ArbitraryLine line{"L",
                             {{double(s.inlines.first), double(s.crosslines.first)},
                              {double(s.inlines.last), double(s.crosslines.last)}}};
    SceneSource source;
    source.dataset = &d;
    source.transfer = &tf;
    ViewState view;
    EXPECT_TRUE(buildScene(source, view, {}).curtain.empty());
    source.line = &line;
    const render::Scene scene = buildScene(source, view, {});
    ASSERT_EQ(scene.curtain.size(), 1u);
    EXPECT_FLOAT_EQ(scene.curtain[0].y1, float(spec.shape.crosslines - 1));
    EXPECT_FLOAT_EQ(scene.curtain[0].z1, float(spec.shape.inlines - 1));
    view.slicePlanesShown = false;
    EXPECT_TRUE(buildScene(source, view, {}).curtain.empty());
}
