# Installs the build into a fresh prefix and checks that the installed penumbra runs --version
# and that the desktop integration files are in place.
# Usage: cmake -DBUILD_DIR=... -DPREFIX=... -DEXPECTED_VERSION=... -P InstallTreeRuns.cmake
file(REMOVE_RECURSE "${PREFIX}")
execute_process(COMMAND "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${PREFIX}"
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed (${rc})")
endif()
execute_process(COMMAND "${PREFIX}/bin/penumbra" --version RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "installed penumbra --version exited ${rc}")
endif()
if(NOT out MATCHES "penumbra ${EXPECTED_VERSION}")
  message(FATAL_ERROR "installed penumbra --version printed '${out}', expected 'penumbra ${EXPECTED_VERSION}'")
endif()
foreach(f share/applications/penumbra.desktop share/icons/hicolor/scalable/apps/penumbra.svg
          share/mime/packages/penumbra.xml share/metainfo/org.penumbra.Penumbra.metainfo.xml)
  if(NOT EXISTS "${PREFIX}/${f}")
    message(FATAL_ERROR "missing from the install tree: ${f}")
  endif()
endforeach()
message(STATUS "install tree OK: ${out}")
