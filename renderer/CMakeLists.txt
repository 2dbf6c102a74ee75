# The directional-occlusion renderer. GLM only: no Qt, no VTK, no Penumbra module, so that this
# folder also builds on its own (cmake -S renderer) on the GPU machine, where only nvcc, cmake and
# carried GLM and EGL/GL headers exist.
cmake_minimum_required(VERSION 3.25)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(PenumbraRenderer LANGUAGES C CXX)
  set(PENUMBRA_RENDERER_STANDALONE ON)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  include(${CMAKE_CURRENT_SOURCE_DIR}/../scripts/cmake/PenumbraDefaults.cmake)
  penumbra_enable_cuda()
  find_package(Threads REQUIRED)
  enable_testing()
endif()

# GLM: the system package, or a carried copy of its headers (-DGLM_INCLUDE_DIR=...).
if(NOT TARGET glm::glm)
  find_package(glm CONFIG QUIET)
endif()
if(NOT TARGET glm::glm)
  find_path(GLM_INCLUDE_DIR glm/glm.hpp REQUIRED)
  add_library(glm::glm INTERFACE IMPORTED)
  target_include_directories(glm::glm SYSTEM INTERFACE ${GLM_INCLUDE_DIR})
endif()

add_library(penumbra_renderer_common STATIC
  common/src/BrickedVolume.cpp
  common/src/BrickPool.cpp
  common/src/Camera.cpp
  common/src/Downsample.cpp
  common/src/Frame.cpp
  common/src/Image.cpp
  common/src/ImageDifference.cpp
  common/src/Scene.cpp)
add_library(Penumbra::renderer_common ALIAS penumbra_renderer_common)
target_include_directories(penumbra_renderer_common PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/common/include>)
target_link_libraries(penumbra_renderer_common PUBLIC glm::glm)
# GLM's experimental extensions (quaternions etc.) and a defined depth convention.
target_compile_definitions(penumbra_renderer_common PUBLIC GLM_ENABLE_EXPERIMENTAL)
penumbra_target_defaults(penumbra_renderer_common)

add_library(penumbra_renderer_cpu STATIC
  cpu/src/CpuRenderer.cpp
  cpu/src/OcclusionKernels.cpp
  cpu/src/OcclusionKernelsAvx2.cpp)
# AVX2 for the vectorised occlusion update only, chosen at run time; no FMA (it would change the
# rounding, and the CPU result must not depend on the machine's instruction set).
set_source_files_properties(cpu/src/OcclusionKernelsAvx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mno-fma;-ffp-contract=off")
add_library(Penumbra::renderer_cpu ALIAS penumbra_renderer_cpu)
target_include_directories(penumbra_renderer_cpu PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/cpu/include>)
target_link_libraries(penumbra_renderer_cpu PUBLIC Penumbra::renderer_common Threads::Threads)
penumbra_target_defaults(penumbra_renderer_cpu)
# The hot loops benefit from -O3 (vectorisation) in every build type but Debug.
target_compile_options(penumbra_renderer_cpu PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O3>)

if(PENUMBRA_HAVE_CUDA)
  add_subdirectory(cuda)
endif()

# penumbra_renderer: backend selection (cpu | cuda | auto) over whatever was built.
add_library(penumbra_renderer STATIC common/src/Backends.cpp common/src/SelfCheck.cpp)
add_library(Penumbra::renderer ALIAS penumbra_renderer)
target_link_libraries(penumbra_renderer PUBLIC Penumbra::renderer_cpu)
if(PENUMBRA_HAVE_CUDA)
  target_link_libraries(penumbra_renderer PUBLIC Penumbra::renderer_cuda)
  target_compile_definitions(penumbra_renderer PRIVATE PENUMBRA_HAVE_CUDA=1)
endif()
penumbra_target_defaults(penumbra_renderer)

if(PENUMBRA_RENDERER_STANDALONE)
  add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../tests/gpu ${CMAKE_BINARY_DIR}/tests-gpu)
elseif(PENUMBRA_BUILD_TESTS)
  penumbra_add_unit_test(renderer_tests
    cpu/tests/test_camera.cpp
    cpu/tests/test_analytic.cpp
    cpu/tests/test_surfaces.cpp
    cpu/tests/test_properties.cpp
    cpu/tests/test_windows.cpp
    cpu/tests/test_batch.cpp
    cpu/tests/test_graph_schedule.cpp
    cpu/tests/test_persistent_tiles.cpp
    cpu/tests/test_cpu_schedule.cpp
    cpu/tests/test_stencil.cpp
    cpu/tests/test_streamed.cpp
    cpu/tests/test_paged.cpp
    common/tests/test_selfcheck.cpp
    common/tests/test_fused_multiply_add.cpp
    common/tests/FusedRaySetup.cpp
    LABEL render LIBS Penumbra::renderer)
  # The ray setup as a compiler that fuses multiply-adds builds it (nvcc's default), on x86-64.
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    set_source_files_properties(common/tests/FusedRaySetup.cpp
      PROPERTIES COMPILE_OPTIONS "-mfma;-ffp-contract=fast")
  endif()
  # The host replays of the CUDA schedules (the product's graph, the batched peer, the
  # persistent-tile design) sample the volume as the CPU backend does (and render gpu_bench's
  # scene, SeismicScene.h, scaled down).
  target_include_directories(renderer_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cpu/src)
endif()
