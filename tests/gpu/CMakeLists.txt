# GPU tests (label gpu) and the GPU benchmark (labels gpu;bench). They need a CUDA device, so CI
# builds them (nvcc is present) but never runs them; tests/gpu/run-on-device.sh builds and runs
# them on the GPU machine from renderer/ alone (cmake -S renderer), with carried GLM and EGL/GL.
if(NOT PENUMBRA_HAVE_CUDA)
  return()
endif()

# The schedules the product's graph is measured against, on its device stages (SchedulePeers.h).
add_library(gpu_schedule_peers STATIC SchedulePeers.cu)
target_link_libraries(gpu_schedule_peers PUBLIC Penumbra::renderer_cuda PRIVATE CUDA::cudart_static)
set_target_properties(gpu_schedule_peers PROPERTIES CUDA_RUNTIME_LIBRARY Static CUDA_STANDARD 17 CUDA_STANDARD_REQUIRED ON)
target_compile_options(gpu_schedule_peers PRIVATE
  $<$<COMPILE_LANGUAGE:CUDA>:--expt-relaxed-constexpr -lineinfo --diag-suppress=20012,20013,20014,20015>)
penumbra_target_defaults(gpu_schedule_peers)

add_executable(gpu_parity gpu_parity.cpp)
target_link_libraries(gpu_parity PRIVATE Penumbra::renderer Penumbra::renderer_fixed8 gpu_schedule_peers)
penumbra_target_defaults(gpu_parity)
add_test(NAME gpu_parity COMMAND gpu_parity)
set_tests_properties(gpu_parity PROPERTIES LABELS gpu SKIP_RETURN_CODE 77 TIMEOUT 600)

add_executable(gpu_bench gpu_bench.cu)
target_link_libraries(gpu_bench PRIVATE Penumbra::renderer_cpu Penumbra::renderer_cuda gpu_schedule_peers CUDA::cudart_static)
set_target_properties(gpu_bench PROPERTIES CUDA_RUNTIME_LIBRARY Static CUDA_STANDARD 17 CUDA_STANDARD_REQUIRED ON)
penumbra_target_defaults(gpu_bench)
add_test(NAME gpu_bench COMMAND gpu_bench)
set_tests_properties(gpu_bench PROPERTIES LABELS "gpu;bench" SKIP_RETURN_CODE 77 TIMEOUT 900)

# Interop needs EGL and the GL dispatch library (from libglvnd); on the GPU machine they come
# from the carried .deb files, which hold only the versioned runtime names.
find_path(PENUMBRA_EGL_INCLUDE_DIR EGL/egl.h)
find_library(PENUMBRA_EGL_LIBRARY NAMES EGL libEGL.so.1)
find_library(PENUMBRA_OPENGL_LIBRARY NAMES OpenGL libOpenGL.so.0)
if(PENUMBRA_GL_INCLUDE_DIR AND PENUMBRA_EGL_INCLUDE_DIR AND PENUMBRA_EGL_LIBRARY AND PENUMBRA_OPENGL_LIBRARY)
  add_executable(gpu_interop gpu_interop.cpp)
  target_include_directories(gpu_interop PRIVATE ${PENUMBRA_EGL_INCLUDE_DIR})
  target_link_libraries(gpu_interop PRIVATE Penumbra::renderer_cuda ${PENUMBRA_EGL_LIBRARY} ${PENUMBRA_OPENGL_LIBRARY})
  penumbra_target_defaults(gpu_interop)
  add_test(NAME gpu_interop COMMAND gpu_interop)
  set_tests_properties(gpu_interop PROPERTIES LABELS gpu SKIP_RETURN_CODE 77 TIMEOUT 300)
else()
  message(STATUS "gpu_interop: not built (needs GL and EGL headers and libOpenGL)")
endif()

add_executable(gpu_streamed gpu_streamed.cpp)
target_link_libraries(gpu_streamed PRIVATE Penumbra::renderer_cpu Penumbra::renderer_cuda)
penumbra_target_defaults(gpu_streamed)
add_test(NAME gpu_streamed COMMAND gpu_streamed)
set_tests_properties(gpu_streamed PROPERTIES LABELS gpu SKIP_RETURN_CODE 77 TIMEOUT 300)

add_executable(gpu_stream_bench gpu_stream_bench.cpp)
target_link_libraries(gpu_stream_bench PRIVATE Penumbra::renderer_cuda)
penumbra_target_defaults(gpu_stream_bench)
add_test(NAME gpu_stream_bench COMMAND gpu_stream_bench --quick)
set_tests_properties(gpu_stream_bench PROPERTIES LABELS "gpu;bench" SKIP_RETURN_CODE 77 TIMEOUT 900)

add_executable(gpu_errors gpu_errors.cpp)
target_link_libraries(gpu_errors PRIVATE Penumbra::renderer_cuda)
penumbra_target_defaults(gpu_errors)
add_test(NAME gpu_errors COMMAND gpu_errors)
set_tests_properties(gpu_errors PROPERTIES LABELS gpu SKIP_RETURN_CODE 77 TIMEOUT 300)

# The real View3D on the GPU machine's X display (tests/gpu/run-view3d.sh carries it with Qt's
# xcb runtime): only in the full build, which has Qt. Linked --as-needed and without the
# workspace library, so that it needs Qt Widgets, OpenGL and xcb but not VTK.
if(TARGET Penumbra::ui_view3d)
  add_executable(gpu_view3d gpu_view3d.cpp)
  target_link_libraries(gpu_view3d PRIVATE Penumbra::ui_view3d Penumbra::scene Penumbra::renderer
                        Penumbra::renderer_fixed8)
  target_link_options(gpu_view3d PRIVATE LINKER:--as-needed)
  penumbra_target_defaults(gpu_view3d)
  add_test(NAME gpu_view3d COMMAND gpu_view3d)
  set_tests_properties(gpu_view3d PROPERTIES LABELS gpu SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()
if(TARGET gpu_view3d)
  add_test(NAME gpu_view3d_links_no_vtk
    COMMAND ${CMAKE_COMMAND} -DBINARY=$<TARGET_FILE:gpu_view3d> -P ${CMAKE_CURRENT_SOURCE_DIR}/View3dLinks.cmake)
  set_tests_properties(gpu_view3d_links_no_vtk PROPERTIES LABELS unit)
endif()
