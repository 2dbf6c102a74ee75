cmake_minimum_required(VERSION 3.25)

project(Penumbra
  VERSION 0.2.0
  DESCRIPTION "Seismic interpretation with directional-occlusion volume rendering"
  HOMEPAGE_URL "https://penumbra.example.org"
  LANGUAGES C CXX)

include(scripts/cmake/PenumbraDefaults.cmake)
include(scripts/cmake/PenumbraTesting.cmake)
include(GNUInstallDirs)
include(FeatureSummary)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)

option(PENUMBRA_BUILD_TESTS "Build the unit, GUI, render, GPU and benchmark tests" ON)
option(PENUMBRA_BUILD_FUZZERS "Build the libFuzzer targets (needs clang)" OFF)

penumbra_enable_cuda()

# --- Dependencies (all from Debian 12 packages; scripts/install-deps installs them) ---------------
find_package(Threads REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json 3.10 CONFIG REQUIRED)
find_package(PROJ CONFIG REQUIRED)
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)
# Non-Qt VTK modules only: Debian's VTK-Qt is built on Qt 5 and must never be linked.
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel FiltersCore FiltersPoints IOXML
  RenderingCore RenderingVolume RenderingVolumeOpenGL2 RenderingOpenGL2 InteractionStyle)
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets OpenGL OpenGLWidgets Test)
if(PENUMBRA_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()

set_package_properties(glm PROPERTIES TYPE REQUIRED PURPOSE "Vector math of the renderer")
set_package_properties(nlohmann_json PROPERTIES TYPE REQUIRED PURPOSE "JSON files and CLI output")
set_package_properties(PROJ PROPERTIES TYPE REQUIRED PURPOSE "CRS and datum transformations")
set_package_properties(GeographicLib PROPERTIES TYPE REQUIRED PURPOSE "UTM/UPS, MGRS, geodesics")
set_package_properties(VTK PROPERTIES TYPE REQUIRED PURPOSE "Horizon gridding and .vtp, benchmark peer")
set_package_properties(Qt6 PROPERTIES TYPE REQUIRED PURPOSE "The desktop application")

# Debian's segyio-config.cmake declares an imported target without a library location, so the
# library is located directly.
find_path(SEGYIO_INCLUDE_DIR segyio/segy.h REQUIRED)
find_library(SEGYIO_LIBRARY segyio REQUIRED)
add_library(Penumbra::segyio UNKNOWN IMPORTED)
set_target_properties(Penumbra::segyio PROPERTIES
  IMPORTED_LOCATION "${SEGYIO_LIBRARY}" INTERFACE_INCLUDE_DIRECTORIES "${SEGYIO_INCLUDE_DIR}")

# Debian's OpenImageIO target lists OpenCV's include folder, which only exists with libopencv-dev
# installed; Penumbra needs just the image I/O library.
find_path(OIIO_INCLUDE_DIR OpenImageIO/imageio.h REQUIRED)
find_library(OIIO_LIBRARY OpenImageIO REQUIRED)
find_library(OIIO_UTIL_LIBRARY OpenImageIO_Util REQUIRED)
file(STRINGS "${OIIO_INCLUDE_DIR}/OpenImageIO/oiioversion.h" _oiio_version REGEX "define OIIO_VERSION_(MAJOR|MINOR|PATCH) ")
string(REGEX REPLACE "[^0-9;]" "" _oiio_version "${_oiio_version}")
list(JOIN _oiio_version "." OpenImageIO_VERSION)
add_library(Penumbra::OpenImageIO INTERFACE IMPORTED)
target_include_directories(Penumbra::OpenImageIO INTERFACE ${OIIO_INCLUDE_DIR})
target_link_libraries(Penumbra::OpenImageIO INTERFACE ${OIIO_LIBRARY} ${OIIO_UTIL_LIBRARY})

# Debian's serial HDF5 (libhdf5-dev), through CMake's FindHDF5; only the C library is used.
# zlib decodes the store's deflated chunks (the reader checks their sizes itself).
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(ZLIB REQUIRED)
add_library(Penumbra::HDF5 INTERFACE IMPORTED)
target_include_directories(Penumbra::HDF5 INTERFACE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_link_libraries(Penumbra::HDF5 INTERFACE ${HDF5_C_LIBRARIES})
target_compile_definitions(Penumbra::HDF5 INTERFACE ${HDF5_C_DEFINITIONS} ${HDF5_DEFINITIONS})

# FFTW 3 in double precision (libfftw3-dev): every Fourier transform of the attributes.
find_path(FFTW_INCLUDE_DIR fftw3.h REQUIRED)
find_library(FFTW_LIBRARY fftw3 REQUIRED)
add_library(Penumbra::FFTW INTERFACE IMPORTED)
target_include_directories(Penumbra::FFTW INTERFACE ${FFTW_INCLUDE_DIR})
target_link_libraries(Penumbra::FFTW INTERFACE ${FFTW_LIBRARY})

if(NOT TARGET Penumbra::GeographicLib)
  add_library(Penumbra::GeographicLib INTERFACE IMPORTED)
  target_include_directories(Penumbra::GeographicLib INTERFACE ${GeographicLib_INCLUDE_DIRS})
  target_link_libraries(Penumbra::GeographicLib INTERFACE ${GeographicLib_LIBRARIES})
endif()

if(PENUMBRA_BUILD_TESTS)
  enable_testing()
  include(GoogleTest)
endif()

# --- Targets ---------------------------------------------------------------------------------------
set(PENUMBRA_SDK_VERSION ${PROJECT_VERSION})
string(REGEX MATCH "^[0-9]+\\.[0-9]+" PENUMBRA_SDK_SOVERSION "${PENUMBRA_SDK_VERSION}")
# What the .debs hold (packaging/): the application and its shared libraries in `penumbra`
# (component runtime, the default), headers and the CMake package in `penumbra-dev`.
set(CMAKE_INSTALL_DEFAULT_COMPONENT_NAME runtime)
add_subdirectory(renderer)
add_subdirectory(modules)
add_subdirectory(resources)
add_subdirectory(ui)
add_subdirectory(app)
add_subdirectory(packaging)
if(PENUMBRA_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(PENUMBRA_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

# --- Configure summary: every option and dependency -------------------------------------------------
message(STATUS "")
message(STATUS "Penumbra ${PROJECT_VERSION} configuration")
message(STATUS "  CMAKE_BUILD_TYPE            ${CMAKE_BUILD_TYPE}")
message(STATUS "  C++ compiler                ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")
message(STATUS "  PENUMBRA_WITH_CUDA          ${PENUMBRA_WITH_CUDA}")
if(PENUMBRA_HAVE_CUDA)
  message(STATUS "  CUDA compiler               ${CMAKE_CUDA_COMPILER} ${CMAKE_CUDA_COMPILER_VERSION}")
  message(STATUS "  CMAKE_CUDA_ARCHITECTURES    ${CMAKE_CUDA_ARCHITECTURES}")
else()
  message(STATUS "  CUDA backend                not built (no nvcc or PENUMBRA_WITH_CUDA=OFF)")
endif()
message(STATUS "  PENUMBRA_SANITIZE           ${PENUMBRA_SANITIZE}")
message(STATUS "  PENUMBRA_WARNINGS_AS_ERRORS ${PENUMBRA_WARNINGS_AS_ERRORS}")
message(STATUS "  PENUMBRA_BUILD_TESTS        ${PENUMBRA_BUILD_TESTS}")
message(STATUS "  PENUMBRA_BUILD_FUZZERS      ${PENUMBRA_BUILD_FUZZERS}")
message(STATUS "  Qt6                         ${Qt6_VERSION}")
message(STATUS "  VTK                         ${VTK_VERSION}")
message(STATUS "  GLM                         ${glm_VERSION}")
message(STATUS "  OpenImageIO                 ${OpenImageIO_VERSION}")
message(STATUS "  PROJ                        ${PROJ_VERSION}")
message(STATUS "  GeographicLib               ${GeographicLib_LIBRARIES}")
message(STATUS "  segyio                      ${SEGYIO_LIBRARY}")
message(STATUS "  nlohmann_json               ${nlohmann_json_VERSION}")
if(PENUMBRA_BUILD_TESTS)
  message(STATUS "  GoogleTest                  ${GTest_VERSION}")
endif()
message(STATUS "")
feature_summary(WHAT ALL)
