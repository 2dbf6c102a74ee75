# penumbra_attributes: seismic attributes (envelope, instantaneous phase and frequency, cosine of
# phase, RMS amplitude, semblance) streamed from a dataset into a new one. FFTW stays behind its
# headers.
add_library(penumbra_attributes STATIC src/Attributes.cpp src/TraceAttributes.cpp)
add_library(Penumbra::attributes ALIAS penumbra_attributes)
target_include_directories(penumbra_attributes PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(penumbra_attributes PUBLIC Penumbra::seismic Penumbra::store Penumbra::volume
  PRIVATE Penumbra::FFTW nlohmann_json::nlohmann_json)
penumbra_target_defaults(penumbra_attributes)

penumbra_add_unit_test(attributes_tests tests/test_attributes.cpp
  LIBS Penumbra::attributes Penumbra::synthetic Penumbra::FFTW)
if(TARGET attributes_tests)
  target_include_directories(attributes_tests PRIVATE src)
endif()
