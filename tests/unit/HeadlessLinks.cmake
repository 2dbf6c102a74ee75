# The headless command line links no Qt Widgets, Qt Gui or Qt OpenGL, directly or through another
# library (ldd lists them all), and still runs. Qt Core is allowed: its command-line parser is used.
# Usage: cmake -DBINARY=<penumbra-cli> -P HeadlessLinks.cmake
execute_process(COMMAND ldd "${BINARY}" OUTPUT_VARIABLE libraries RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "ldd ${BINARY} failed (${rc})")
endif()
foreach(forbidden Qt6Widgets Qt6Gui Qt6OpenGL Qt6OpenGLWidgets)
  if(libraries MATCHES "lib${forbidden}\\.so")
    message(FATAL_ERROR "${BINARY} links lib${forbidden}:\n${libraries}")
  endif()
endforeach()
if(NOT libraries MATCHES "libQt6Core\\.so")
  message(FATAL_ERROR "${BINARY} does not link Qt Core at all: is this the right binary?")
endif()
execute_process(COMMAND "${BINARY}" render --help OUTPUT_VARIABLE help RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR NOT help MATCHES "--shading")
  message(FATAL_ERROR "${BINARY} render --help failed (${rc}):\n${help}")
endif()
