# ctest sdk_private_headers: ui/, app/ and modules/ include only the renderer's public headers
# (renderer/common/include), never one of its internals (renderer/common/internal, the backends'
# own headers): a host gets no more than they do.
#   cmake -DSOURCE=<source dir> -P PrivateHeaders.cmake
cmake_minimum_required(VERSION 3.25)
file(GLOB internal RELATIVE "${SOURCE}/renderer/common/internal/penumbra/render"
     "${SOURCE}/renderer/common/internal/penumbra/render/*.h")
list(APPEND internal CpuRenderer.h CudaRenderer.h)
file(GLOB_RECURSE sources "${SOURCE}/ui/*.cpp" "${SOURCE}/ui/*.h" "${SOURCE}/app/*.cpp"
     "${SOURCE}/app/*.h" "${SOURCE}/modules/*.cpp" "${SOURCE}/modules/*.h")
set(found "")
foreach(file IN LISTS sources)
  # Tests may look inside (they replay stages); the product may not.
  if(file MATCHES "/tests/")
    continue()
  endif()
  file(STRINGS "${file}" includes REGEX "#include \"penumbra/render/")
  foreach(line IN LISTS includes)
    foreach(header IN LISTS internal)
      if(line MATCHES "penumbra/render/${header}\"")
        list(APPEND found "${file}: ${header}")
      endif()
    endforeach()
  endforeach()
endforeach()
if(found)
  string(REPLACE ";" "\n  " found "${found}")
  message(FATAL_ERROR "private renderer headers included:\n  ${found}")
endif()
list(LENGTH sources count)
message(STATUS "${count} files include only public renderer headers")
