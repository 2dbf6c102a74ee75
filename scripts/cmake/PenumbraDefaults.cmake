# Per-target defaults shared by every Penumbra target (C++20, warnings, sanitizers) and the
# optional CUDA language. Included by the top-level CMakeLists.txt and by renderer/ when that
# folder is built on its own (the GPU machine has no Qt or VTK).
include_guard(GLOBAL)

set(PENUMBRA_SANITIZE "" CACHE STRING "Sanitizers applied to every Penumbra target, e.g. address;undefined")
option(PENUMBRA_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(PENUMBRA_WITH_CUDA "Build the CUDA backend when nvcc is found" ON)

function(penumbra_target_defaults target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  set_target_properties(${target} PROPERTIES CXX_EXTENSIONS OFF POSITION_INDEPENDENT_CODE ON)
  target_compile_options(${target} PRIVATE
    $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra>
    $<$<COMPILE_LANGUAGE:CUDA>:-Xcompiler=-Wall,-Wextra>)
  if(PENUMBRA_WARNINGS_AS_ERRORS)
    target_compile_options(${target} PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-Werror>)
  endif()
  if(PENUMBRA_SANITIZE)
    list(JOIN PENUMBRA_SANITIZE "," _sanitizers)
    target_compile_options(${target} PRIVATE
      $<$<COMPILE_LANGUAGE:CXX,C>:-fsanitize=${_sanitizers} -fno-omit-frame-pointer -fno-sanitize-recover=all>)
    target_link_options(${target} PRIVATE -fsanitize=${_sanitizers})
  endif()
endfunction()

# Links the static libraries `archives` whole into the shared library `target` (the SDK's
# libraries: every exported function is in it, not only what its own code reaches), after
# compiling them position-independent with hidden visibility, so that only their
# PENUMBRA_*_EXPORT API is visible. Link options are no dependencies, so the archives are also
# LINK_DEPENDS: the library relinks whenever one changes.
function(penumbra_link_archives_whole target)
  set(files "")
  foreach(lib IN LISTS ARGN)
    set_target_properties(${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden
      VISIBILITY_INLINES_HIDDEN ON)
    list(APPEND files $<TARGET_FILE:${lib}>)
  endforeach()
  target_link_options(${target} PRIVATE "LINKER:--whole-archive" ${files} "LINKER:--no-whole-archive")
  add_dependencies(${target} ${ARGN})
  set_property(TARGET ${target} APPEND PROPERTY LINK_DEPENDS ${files})
endfunction()

# Enables CUDA only where nvcc exists, so that the project also builds on machines without it.
macro(penumbra_enable_cuda)
  set(PENUMBRA_HAVE_CUDA OFF)
  if(PENUMBRA_WITH_CUDA)
    include(CheckLanguage)
    check_language(CUDA)
    if(CMAKE_CUDA_COMPILER)
      if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
        # Native code for Hopper (the benchmark card) plus PTX that any newer or older (>= Turing)
        # driver can JIT, so a desktop card works too.
        set(CMAKE_CUDA_ARCHITECTURES "75-virtual;90-real")
      endif()
      enable_language(CUDA)
      find_package(CUDAToolkit REQUIRED)
      set(PENUMBRA_HAVE_CUDA ON)
    endif()
  endif()
endmacro()
