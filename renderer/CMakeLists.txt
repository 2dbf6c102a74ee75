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
include(GNUInstallDirs)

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
# include/: the SDK's public headers (installed); internal/: the stages' shared math and frame
# data, for the backends and their tests only (never installed, never included by ui/ or app/:
# test sdk_public_headers). Export.h is generated (GenerateExportHeader, below).
target_include_directories(penumbra_renderer_common PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/common/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/common/internal>)
target_link_libraries(penumbra_renderer_common PUBLIC glm::glm)
# GLM's experimental extensions (quaternions etc.) and a defined depth convention.
target_compile_definitions(penumbra_renderer_common PUBLIC GLM_ENABLE_EXPERIMENTAL)
penumbra_target_defaults(penumbra_renderer_common)

add_library(penumbra_renderer_cpu STATIC
  cpu/src/CpuRenderer.cpp
  cpu/src/FrameRenderers.cpp
  cpu/src/frame/FrameRenderer.h
  cpu/src/frame/RaySetup.h
  cpu/src/frame/MarchComposite.h
  cpu/src/frame/OcclusionWindows.h
  cpu/src/frame/StripScheduler.h
  cpu/src/OcclusionKernels.cpp
  cpu/src/OcclusionKernelsAvx2.cpp)
# AVX2 for the vectorised occlusion update only, chosen at run time; no FMA (it would change the
# rounding, and the CPU result must not depend on the machine's instruction set).
set_source_files_properties(cpu/src/OcclusionKernelsAvx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mno-fma;-ffp-contract=off")
add_library(Penumbra::renderer_cpu ALIAS penumbra_renderer_cpu)
target_include_directories(penumbra_renderer_cpu PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/cpu/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cpu/src)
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

# Penumbra::Render, the SDK's renderer (docs/sdk.md): the libraries above as one shared object
# with only the public API (PENUMBRA_RENDER_EXPORT) visible, and no Qt. The application links the
# static libraries; hosts link this.
if(TARGET penumbra_renderer_cuda)
  set_target_properties(penumbra_renderer_cuda PROPERTIES POSITION_INDEPENDENT_CODE ON
    CXX_VISIBILITY_PRESET hidden CUDA_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
endif()
add_library(penumbra_render SHARED common/src/RenderLibrary.cpp)
add_library(Penumbra::Render ALIAS penumbra_render)
penumbra_link_archives_whole(penumbra_render penumbra_renderer_common penumbra_renderer_cpu
  penumbra_renderer)
target_link_libraries(penumbra_render PUBLIC glm::glm PRIVATE Threads::Threads)
if(TARGET penumbra_renderer_cuda)
  target_link_libraries(penumbra_render PRIVATE penumbra_renderer_cuda)
endif()
target_include_directories(penumbra_render PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/common/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_definitions(penumbra_render PUBLIC GLM_ENABLE_EXPERIMENTAL)
if(NOT DEFINED PENUMBRA_SDK_VERSION)
  set(PENUMBRA_SDK_VERSION 0.2.0)
endif()
string(REGEX MATCH "^[0-9]+\\.[0-9]+" PENUMBRA_SDK_SOVERSION "${PENUMBRA_SDK_VERSION}")
set_target_properties(penumbra_render PROPERTIES OUTPUT_NAME penumbra-render EXPORT_NAME Render
  VERSION ${PENUMBRA_SDK_VERSION} SOVERSION ${PENUMBRA_SDK_SOVERSION}
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_compile_definitions(penumbra_render PRIVATE PENUMBRA_RENDER_VERSION="${PENUMBRA_SDK_VERSION}")
include(GenerateExportHeader)
generate_export_header(penumbra_render BASE_NAME PENUMBRA_RENDER
  EXPORT_FILE_NAME ${CMAKE_CURRENT_BINARY_DIR}/generated/penumbra/render/Export.h)
# Installed: the shared object with the application (component runtime), its public headers and
# CMake targets with the development files (penumbra-dev). Nothing from common/internal.
install(TARGETS penumbra_render EXPORT PenumbraRenderTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT runtime NAMELINK_COMPONENT development)
install(DIRECTORY common/include/penumbra ${CMAKE_CURRENT_BINARY_DIR}/generated/penumbra
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT development)
install(EXPORT PenumbraRenderTargets NAMESPACE Penumbra:: COMPONENT development
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Penumbra)

# The CPU renderer with the GPU's 8-bit trilinear weights, for the tests that explain the CPU–GPU
# difference only (renderer/cpu/tests/Fixed8Renderer.h): the product carries the exact weights.
if(PENUMBRA_RENDERER_STANDALONE OR PENUMBRA_BUILD_TESTS)
  add_library(penumbra_renderer_fixed8 STATIC cpu/tests/Fixed8Renderer.cpp cpu/tests/Fixed8Renderer.h)
  add_library(Penumbra::renderer_fixed8 ALIAS penumbra_renderer_fixed8)
  target_include_directories(penumbra_renderer_fixed8 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cpu/tests
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cpu/src)
  target_link_libraries(penumbra_renderer_fixed8 PUBLIC Penumbra::renderer_cpu)
  penumbra_target_defaults(penumbra_renderer_fixed8)
endif()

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
    cpu/tests/test_cpu_schedule.cpp
    cpu/tests/test_stencil.cpp
    cpu/tests/test_light.cpp
    cpu/tests/test_streamed.cpp
    cpu/tests/test_paged.cpp
    common/tests/test_selfcheck.cpp
    common/tests/test_fused_multiply_add.cpp
    common/tests/FusedRaySetup.cpp
    LABEL render LIBS Penumbra::renderer Penumbra::renderer_fixed8)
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
