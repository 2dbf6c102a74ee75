# penumbra_scene: the headless scene layer between the interpretation model and the renderer:
# survey + transfer function + horizons + camera → render::Scene, the demo survey, image files
# (OpenImageIO) and the project's view in the renderer's terms. No widgets: the command line
# renders through it, and so does the workspace. Qt Core only for the demo survey's data folder
# (QStandardPaths).
add_library(penumbra_scene STATIC
  src/RenderScene.cpp
  src/DemoSurvey.cpp
  src/ImageFiles.cpp
  src/ProjectScene.cpp
  src/StreamedVolume.cpp
  src/SceneBuilder.cpp)
add_library(Penumbra::scene ALIAS penumbra_scene)
target_include_directories(penumbra_scene PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(penumbra_scene
  PUBLIC Penumbra::seismic Penumbra::store Penumbra::tf Penumbra::project Penumbra::renderer_common
  PRIVATE Penumbra::synthetic Penumbra::OpenImageIO Qt6::Core)
penumbra_target_defaults(penumbra_scene)

penumbra_add_unit_test(scene_tests tests/test_streamed_volume.cpp tests/test_light_direction.cpp
  tests/test_default_transfer.cpp tests/test_curtain.cpp
  LIBS Penumbra::scene Penumbra::synthetic Penumbra::renderer)
