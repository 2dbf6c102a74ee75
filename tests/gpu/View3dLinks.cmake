# gpu_view3d, the program that travels to the GPU machine with Qt's xcb runtime, needs Qt Widgets
# and OpenGL but no VTK: ldd lists every library it would load, directly or through another.
# Usage: cmake -DBINARY=<gpu_view3d> -P View3dLinks.cmake
execute_process(COMMAND ldd "${BINARY}" OUTPUT_VARIABLE libraries RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "ldd ${BINARY} failed (${rc})")
endif()
if(libraries MATCHES "libvtk[A-Za-z]*-[0-9.]+\\.so")
  message(FATAL_ERROR "${BINARY} links VTK (${CMAKE_MATCH_0}):\n${libraries}")
endif()
foreach(needed Qt6Widgets Qt6OpenGLWidgets)
  if(NOT libraries MATCHES "lib${needed}\\.so")
    message(FATAL_ERROR "${BINARY} does not link lib${needed}: is this the right binary?")
  endif()
endforeach()
