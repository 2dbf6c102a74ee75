# A host that is not Penumbra (issue "A suite module a host application can embed", part 3): a
# separate project, configured against an installed Penumbra (CMAKE_PREFIX_PATH=<prefix>), never
# against its build tree. tests/sdk/HostAgainstInstall.cmake installs, configures, builds and runs
# it as the ctest test sdk_host.
cmake_minimum_required(VERSION 3.25)
project(PenumbraSdkHost LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(Penumbra 0.2 REQUIRED COMPONENTS Render)

# Penumbra::Render alone: no Qt on this program's link line.
add_executable(render_only render_only.cpp)
target_link_libraries(render_only PRIVATE Penumbra::Render)

enable_testing()
add_test(NAME render_only COMMAND render_only)
