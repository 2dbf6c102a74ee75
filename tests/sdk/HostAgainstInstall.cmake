# ctest sdk_host: installs Penumbra into a staging prefix (both .deb components: runtime and
# development), checks that only public headers were installed, then configures tests/sdk against
# that prefix (never the build tree), builds it and runs its tests.
#   cmake -DBUILD=<build dir> -DSOURCE=<source dir> -DWORK=<scratch> -P HostAgainstInstall.cmake
cmake_minimum_required(VERSION 3.25)
file(REMOVE_RECURSE "${WORK}")
set(stage "${WORK}/stage")
foreach(component runtime development)
  execute_process(COMMAND ${CMAKE_COMMAND} --install "${BUILD}" --prefix "${stage}"
                          --component ${component}
                  RESULT_VARIABLE rc OUTPUT_QUIET)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "cmake --install --component ${component} failed (${rc})")
  endif()
endforeach()

# Public headers only: nothing from the renderer's internal/ folder, no backend class.
file(GLOB installed RELATIVE "${stage}/include/penumbra/render" "${stage}/include/penumbra/render/*")
file(GLOB internal RELATIVE "${SOURCE}/renderer/common/internal/penumbra/render"
     "${SOURCE}/renderer/common/internal/penumbra/render/*.h")
list(APPEND internal CpuRenderer.h CudaRenderer.h)
foreach(header IN LISTS internal)
  if(header IN_LIST installed)
    message(FATAL_ERROR "private renderer header installed: include/penumbra/render/${header}")
  endif()
endforeach()
foreach(header Renderer.h Scene.h Camera.h Image.h Backends.h Export.h)
  if(NOT header IN_LIST installed)
    message(FATAL_ERROR "public header not installed: include/penumbra/render/${header}")
  endif()
endforeach()
list(LENGTH installed count)
message(STATUS "${count} public renderer headers installed: ${installed}")

# The widget library's headers: exactly ui/include's (and the generated Export.h); nothing of
# the workspace's own (MainWindow.h, Workspace.h, the docks and views in ui/src).
file(GLOB installed_ui RELATIVE "${stage}/include/penumbra/ui" "${stage}/include/penumbra/ui/*")
file(GLOB public_ui RELATIVE "${SOURCE}/ui/include/penumbra/ui" "${SOURCE}/ui/include/penumbra/ui/*.h")
list(APPEND public_ui Export.h)
list(SORT installed_ui)
list(SORT public_ui)
if(NOT installed_ui STREQUAL public_ui)
  message(FATAL_ERROR "installed include/penumbra/ui is ${installed_ui}, not the public ${public_ui}")
endif()
foreach(lib penumbra-render penumbra-data penumbra-widgets)
  if(NOT EXISTS "${stage}/lib/lib${lib}.so.0.2")
    message(FATAL_ERROR "lib${lib}.so.0.2 not installed")
  endif()
endforeach()

# A project for the plugin host, made by the installed command line.
execute_process(COMMAND "${stage}/bin/penumbra-cli" synth --size 40 --out "${WORK}/dataset"
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
execute_process(COMMAND "${stage}/bin/penumbra-cli" new-project --volume "${WORK}/dataset"
                        --horizon "${WORK}/dataset/horizon_1.txt" --out "${WORK}/project/p.penumbra"
                RESULT_VARIABLE rc2 OUTPUT_QUIET)
execute_process(COMMAND "${stage}/bin/penumbra-cli" render --project "${WORK}/project/p.penumbra"
                        --backend cpu --width 320 --height 240 --out "${WORK}/project.png"
                RESULT_VARIABLE rc3 OUTPUT_QUIET)
# The plugin host gets a copy: closing its workspace keeps the slice it stepped to (view state).
file(COPY "${WORK}/project/" DESTINATION "${WORK}/plugin-project")
if(NOT rc EQUAL 0 OR NOT rc2 EQUAL 0 OR NOT rc3 EQUAL 0)
  message(FATAL_ERROR "the installed penumbra-cli could not make and render a project (${rc}, ${rc2}, ${rc3})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S "${SOURCE}/tests/sdk" -B "${WORK}/build" -G Ninja
                        -DCMAKE_BUILD_TYPE=Release "-DCMAKE_PREFIX_PATH=${stage}"
                        "-DPENUMBRA_SDK_PROJECT=${WORK}/project/p.penumbra"
                        "-DPENUMBRA_SDK_PROJECT_IMAGE=${WORK}/project.png"
                        "-DPENUMBRA_SDK_PLUGIN_PROJECT=${WORK}/plugin-project/p.penumbra"
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring tests/sdk against ${stage} failed (${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build "${WORK}/build" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "building tests/sdk failed (${rc})")
endif()
# Penumbra::Render alone: Qt nowhere on the host's link line.
file(READ "${WORK}/build/build.ninja" ninja)
string(FIND "${ninja}" "build render_only:" at)
string(SUBSTRING "${ninja}" ${at} 4000 rule)
string(REGEX MATCH "LINK_LIBRARIES = [^\n]*" link "${rule}")
if(link STREQUAL "" OR link MATCHES "Qt")
  message(FATAL_ERROR "render_only's link line is missing or names Qt: ${link}")
endif()
if(NOT link MATCHES "penumbra-render")
  message(FATAL_ERROR "render_only does not link the installed libpenumbra-render: ${link}")
endif()
execute_process(COMMAND ${CMAKE_CTEST_COMMAND} --test-dir "${WORK}/build" --output-on-failure
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the tests/sdk host's tests failed (${rc})")
endif()
