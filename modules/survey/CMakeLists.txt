# penumbra_survey: survey geometry (line ranges, Z axis, IL/XL <-> X/Y affine transform) and
# georeferencing (PROJ for CRS and datum shifts, GeographicLib for UTM/UPS, MGRS and geodesics).
add_library(penumbra_survey STATIC src/Survey.cpp src/Geodesy.cpp src/SurveyJson.cpp)
add_library(Penumbra::survey ALIAS penumbra_survey)
target_include_directories(penumbra_survey PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(penumbra_survey
  PUBLIC Penumbra::core nlohmann_json::nlohmann_json
  PRIVATE PROJ::proj Penumbra::GeographicLib)
penumbra_target_defaults(penumbra_survey)

penumbra_add_unit_test(survey_tests tests/test_survey.cpp tests/test_geodesy.cpp
  LIBS Penumbra::survey Penumbra::GeographicLib)
