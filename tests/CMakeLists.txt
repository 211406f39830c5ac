include(GoogleTest)
find_package(GTest REQUIRED)

# One folder per host stage (tests/README.md); a test is named after what it
# tests (kernels/raster.cl ↔ tests/opencl/raster_test.cpp).
# Labels: unit needs no OpenCL device; kernel runs kernels on PoCL; stress and
# slow are kept for the numerical-stability and long cases.
function(clshade_test path label)
  get_filename_component(name ${path} NAME_WE)
  add_executable(${name} ${path}.cpp ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE GTest::gtest_main ${CLSHADE_TEST_LIBS})
  target_compile_definitions(${name} PRIVATE
    CLSHADE_SOURCE_DIR="${CMAKE_SOURCE_DIR}" CLSHADE_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

set(CLSHADE_TEST_LIBS clshade_scene)
clshade_test(scene/scene_loader_test unit)
set(CLSHADE_TEST_LIBS clshade_geometry)
clshade_test(geometry/mesh_test unit)
clshade_test(geometry/displacement_test unit)
set(CLSHADE_TEST_LIBS clshade_image)
clshade_test(image/image_test unit)
set(CLSHADE_TEST_LIBS clshade_verify)
clshade_test(reference/reference_test unit)
set(CLSHADE_TEST_LIBS clshade_backend clshade_verify)
clshade_test(reference/shadow_test unit)
set(CLSHADE_TEST_LIBS clshade_app)
clshade_test(reference/transparency_test unit)
set(CLSHADE_TEST_LIBS clshade_backend clshade_verify)
clshade_test(reference/shadow_stress_test stress)
set(CLSHADE_TEST_LIBS clshade_opencl clshade_verify)
clshade_test(opencl/lighting_test kernel)
clshade_test(opencl/raster_test kernel)
clshade_test(opencl/passes_test kernel)
clshade_test(opencl/visibility_test kernel)
clshade_test(opencl/shadow_shading_test kernel)
clshade_test(opencl/shadow_raycast_test kernel)
clshade_test(opencl/shadow_raycast_bench_test slow)
clshade_test(opencl/shadow_volume_test kernel)
set(CLSHADE_TEST_LIBS clshade_app)
clshade_test(app/scenes_test kernel)
clshade_test(app/cli_test kernel)
add_dependencies(cli_test clshade)
clshade_test(app/meshtool_test kernel)
add_dependencies(meshtool_test clshade)
clshade_test(app/batch_test kernel)
add_dependencies(batch_test clshade)
clshade_test(app/bench_suite_test unit)
clshade_test(app/bench_test kernel)
add_dependencies(bench_test clshade)
clshade_test(stress/stress_test stress)
clshade_test(geometry/displacement_stress_test stress)

# The llvmpipe peer (tools/peer/): its test where the peer is built, on the
# same condition (EGL and libOpenGL found).
include(${CMAKE_SOURCE_DIR}/tools/peer/find_gl.cmake)
if(CLSHADE_PEER_GL_FOUND)
  set(CLSHADE_TEST_LIBS clshade_verify)
  clshade_test(peer/peer_test kernel)
  add_dependencies(peer_test llvmpipe_peer)
endif()

# Batch renders through a real single-node Slurm (tests/cluster/slurm_test.sh,
# docs/cluster.md): as root; skipped, saying why, otherwise.
add_test(NAME slurm_cluster COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster/slurm_test.sh $<TARGET_FILE:clshade>)
set_tests_properties(slurm_cluster PROPERTIES LABELS cluster SKIP_RETURN_CODE 77 TIMEOUT 240)
