include(GoogleTest)
find_package(GTest REQUIRED)

# Labels: unit needs no OpenCL device; kernel runs kernels on PoCL; stress and
# slow are kept for the numerical-stability and long cases.
function(clshade_test name label)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main ${CLSHADE_TEST_LIBS})
  target_compile_definitions(${name} PRIVATE
    CLSHADE_SOURCE_DIR="${CMAKE_SOURCE_DIR}" CLSHADE_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

set(CLSHADE_TEST_LIBS clshade_scene)
clshade_test(test_scene_loader unit)
set(CLSHADE_TEST_LIBS clshade_mesh)
clshade_test(test_mesh unit)
set(CLSHADE_TEST_LIBS clshade_reference)
clshade_test(test_reference unit)
set(CLSHADE_TEST_LIBS clshade_opencl clshade_reference)
clshade_test(test_kernels kernel)
clshade_test(test_raster kernel)
set(CLSHADE_TEST_LIBS clshade_app)
clshade_test(test_scenes kernel)
clshade_test(test_cli kernel)
add_dependencies(test_cli clshade)
clshade_test(test_mesh_tool kernel)
add_dependencies(test_mesh_tool clshade)
clshade_test(test_batch kernel)
add_dependencies(test_batch clshade)
clshade_test(test_bench_suite unit)
clshade_test(test_bench kernel)
add_dependencies(test_bench clshade)
clshade_test(test_stress stress)

# The llvmpipe peer (tools/peer/): its test where the peer is built, on the
# same condition (EGL and libOpenGL found).
include(${CMAKE_SOURCE_DIR}/tools/peer/find_gl.cmake)
if(CLSHADE_PEER_GL_FOUND)
  set(CLSHADE_TEST_LIBS clshade_reference)
  clshade_test(test_peer kernel)
  add_dependencies(test_peer llvmpipe_peer)
endif()
