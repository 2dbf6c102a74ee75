# penumbra_renderer_cuda: the CUDA backend (volume in a 3D texture, ping-pong occlusion buffers,
# one launch per interval in a CUDA graph), with CUDA-OpenGL interop for its device images where
# GL headers exist. The runtime is linked statically, so machines without CUDA run the same
# binaries and simply report no device.
find_path(PENUMBRA_GL_INCLUDE_DIR GL/gl.h)
add_library(penumbra_renderer_cuda STATIC src/CudaRenderer.cu)
if(PENUMBRA_GL_INCLUDE_DIR)
  target_sources(penumbra_renderer_cuda PRIVATE src/GlInterop.cu)
  target_include_directories(penumbra_renderer_cuda PRIVATE ${PENUMBRA_GL_INCLUDE_DIR})
  target_compile_definitions(penumbra_renderer_cuda PRIVATE PENUMBRA_HAVE_GL_INTEROP=1)
endif()
add_library(Penumbra::renderer_cuda ALIAS penumbra_renderer_cuda)
target_include_directories(penumbra_renderer_cuda PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(penumbra_renderer_cuda PUBLIC Penumbra::renderer_common PRIVATE CUDA::cudart_static)
# CMake 3.25 knows no C++20 dialect flag for nvcc 13; the CUDA sources need only C++17.
set_target_properties(penumbra_renderer_cuda PROPERTIES CUDA_RUNTIME_LIBRARY Static CUDA_STANDARD 17 CUDA_STANDARD_REQUIRED ON)
target_compile_options(penumbra_renderer_cuda PRIVATE
  $<$<COMPILE_LANGUAGE:CUDA>:--expt-relaxed-constexpr -lineinfo --diag-suppress=20012,20013,20014,20015>)
penumbra_target_defaults(penumbra_renderer_cuda)
