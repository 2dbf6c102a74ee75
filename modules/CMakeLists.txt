# One library target per domain; none of them links a widget toolkit.
add_subdirectory(core)
add_subdirectory(volume)
add_subdirectory(survey)
add_subdirectory(store)
add_subdirectory(seismic)
add_subdirectory(attributes)
add_subdirectory(horizons)
add_subdirectory(synthetic)
add_subdirectory(tf)
add_subdirectory(project)
add_subdirectory(scene)

# Penumbra::Data, the SDK's data library (docs/sdk.md): survey, volumes and the store, SEG-Y,
# attributes, horizons and tracking, transfer functions, projects and the scene builder, as one shared
# object with only the public API (PENUMBRA_DATA_EXPORT) visible. The libraries above, linked
# whole; the application links them as static libraries.
set(_data_libs penumbra_core penumbra_volume penumbra_survey penumbra_store penumbra_seismic
  penumbra_attributes
  penumbra_horizons penumbra_synthetic penumbra_tf penumbra_project penumbra_scene)
add_library(penumbra_data SHARED data/DataLibrary.cpp)
add_library(Penumbra::Data ALIAS penumbra_data)
penumbra_link_archives_whole(penumbra_data ${_data_libs})
# Again as plain archives, for what they link in turn (HDF5, segyio, PROJ, GeographicLib, zlib,
# OpenImageIO, Qt Core for the demo survey's folder).
target_link_libraries(penumbra_data PUBLIC Penumbra::Render glm::glm nlohmann_json::nlohmann_json
  PRIVATE ${_data_libs})
set(_data_includes "")
foreach(module core volume survey store seismic attributes horizons synthetic tf project scene)
  list(APPEND _data_includes $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/${module}/include>)
endforeach()
target_include_directories(penumbra_data PUBLIC ${_data_includes}
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# INSTALL_RPATH: libpenumbra-render.so beside it, also when a plugin loads it (dlopen).
set_target_properties(penumbra_data PROPERTIES OUTPUT_NAME penumbra-data EXPORT_NAME Data
  VERSION ${PENUMBRA_SDK_VERSION} SOVERSION ${PENUMBRA_SDK_SOVERSION}
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON INSTALL_RPATH "$ORIGIN")
penumbra_target_defaults(penumbra_data)
include(GenerateExportHeader)
generate_export_header(penumbra_data BASE_NAME PENUMBRA_DATA
  EXPORT_FILE_NAME ${CMAKE_CURRENT_BINARY_DIR}/generated/penumbra/data/Export.h)
install(TARGETS penumbra_data EXPORT PenumbraDataTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT runtime NAMELINK_COMPONENT development)
foreach(module core volume survey store seismic attributes horizons synthetic tf project scene)
  install(DIRECTORY ${module}/include/penumbra DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
    COMPONENT development)
endforeach()
install(DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/generated/penumbra DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  COMPONENT development)
install(EXPORT PenumbraDataTargets NAMESPACE Penumbra:: COMPONENT development
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Penumbra)
target_compile_definitions(penumbra_data PRIVATE PENUMBRA_DATA_VERSION="${PENUMBRA_SDK_VERSION}")
