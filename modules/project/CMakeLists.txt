# penumbra_project: one project per survey. A folder holding <name>.penumbra (a JSON manifest with
# a schema_version) and its data beside it; atomic saves, recovery files, a lock file, migrations.
add_library(penumbra_project STATIC src/Project.cpp src/ProjectLock.cpp)
add_library(Penumbra::project ALIAS penumbra_project)
target_include_directories(penumbra_project PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(penumbra_project
  PUBLIC Penumbra::survey Penumbra::horizons Penumbra::tf
  PRIVATE Penumbra::core nlohmann_json::nlohmann_json)
penumbra_target_defaults(penumbra_project)

penumbra_add_unit_test(project_tests tests/test_project.cpp tests/test_project_crash.cpp tests/test_project_lock.cpp
  LIBS Penumbra::project Penumbra::synthetic nlohmann_json::nlohmann_json TIMEOUT 600)
if(PENUMBRA_BUILD_TESTS)
  target_compile_definitions(project_tests PRIVATE
    PENUMBRA_PROJECT_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/tests/data")
endif()
