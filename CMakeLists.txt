cmake_minimum_required(VERSION 3.20)
project(clshade VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(CLSHADE_TESTS "Build the test suite" ON)
option(CLSHADE_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
if(CLSHADE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# libFuzzer targets for the scene and mesh loaders (tools/fuzz/, README
# "Fuzzing and sanitizers"); clang only. Everything in this configuration is
# built with ASan and UBSan (UB is fatal) and libFuzzer's coverage, so the
# libraries the targets link are instrumented too. Run: tools/fuzz/run.sh.
option(CLSHADE_FUZZ "Build the libFuzzer targets (clang; implies ASan/UBSan everywhere)" OFF)
if(CLSHADE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "CLSHADE_FUZZ needs clang (e.g. -DCMAKE_CXX_COMPILER=clang++-14)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g -Wno-unknown-warning-option)
  add_link_options(-fsanitize=address,undefined)
  foreach(target fuzz_scene_loader fuzz_mesh_loader)
    add_executable(${target} tools/fuzz/${target}.cpp)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
  endforeach()
  target_link_libraries(fuzz_scene_loader PRIVATE clshade_scene)
  target_link_libraries(fuzz_mesh_loader PRIVATE clshade_mesh)
endif()

set(CL_HPP_TARGET_OPENCL_VERSION 120)
find_package(OpenCL REQUIRED)
find_package(glm REQUIRED)
find_package(OpenMesh REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(PkgConfig REQUIRED)
# OpenImageIO's CMake target drags in a non-existent OpenCV include path on
# Debian 12; its pkg-config module does not.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)

# Kernels are embedded in the binary: includes are inlined on the host with
# #line markers (PoCL's -I handling is unreliable), so the program cache key is
# exactly the bytes that get built.
set(CLSHADE_KERNELS
  kernels/clshade_types.h
  kernels/lighting.cl
  kernels/vertex_stage.cl
  kernels/polygon_stage.cl
  kernels/setup.cl
  kernels/raster.cl
  kernels/shade.cl
  kernels/shade_x8.cl
  kernels/output.cl
  kernels/probes.cl
)
set(EMBEDDED_KERNELS_CPP ${CMAKE_BINARY_DIR}/embedded_kernels.cpp)
string(REPLACE ";" "|" CLSHADE_KERNELS_ARG "${CLSHADE_KERNELS}")
add_custom_command(
  OUTPUT ${EMBEDDED_KERNELS_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${EMBEDDED_KERNELS_CPP} -DSRC_DIR=${CMAKE_SOURCE_DIR}
          "-DFILES=${CLSHADE_KERNELS_ARG}" -P ${CMAKE_SOURCE_DIR}/tools/embed_kernels.cmake
  DEPENDS ${CLSHADE_KERNELS} tools/embed_kernels.cmake
  COMMENT "Embedding OpenCL kernels" VERBATIM)

# One library per stage, so each can be built and tested on its own.
function(clshade_library name)
  add_library(${name} STATIC ${ARGN})
  target_include_directories(${name} PUBLIC ${CMAKE_SOURCE_DIR}/host ${CMAKE_SOURCE_DIR})
  target_compile_options(${name} PRIVATE -Wall -Wextra)
endfunction()

clshade_library(clshade_scene host/errors.cpp host/atomic_file.cpp host/scene.cpp host/scene_loader.cpp host/strict_json.cpp host/camera.cpp)
target_link_libraries(clshade_scene PUBLIC glm::glm nlohmann_json::nlohmann_json fmt::fmt)
target_compile_definitions(clshade_scene PUBLIC GLM_FORCE_XYZW_ONLY)

clshade_library(clshade_mesh host/mesh_io.cpp host/mesh_importer.cpp host/mesh_off.cpp
  host/mesh_scan.cpp host/mesh_scan_ply.cpp host/primitives.cpp host/vertex_normals.cpp
  host/triangulate.cpp host/geometry.cpp)
target_link_libraries(clshade_mesh PUBLIC clshade_scene OpenMeshCore OpenMeshTools)
# OpenMesh's headers need M_PI and friends.
target_compile_definitions(clshade_mesh PUBLIC _USE_MATH_DEFINES)

clshade_library(clshade_image host/image.cpp host/image_io.cpp host/compare.cpp)
target_link_libraries(clshade_image PUBLIC clshade_scene PkgConfig::OIIO)

clshade_library(clshade_reference host/reference/illumination.cpp host/reference/scanline.cpp host/reference/reference_comparison.cpp
  host/reference/reference_renderer.cpp)
target_link_libraries(clshade_reference PUBLIC clshade_mesh clshade_image)

clshade_library(clshade_opencl host/opencl/runtime.cpp host/opencl/program_cache.cpp
  host/opencl/kernel_source.cpp host/opencl/specialisation.cpp host/opencl/device_records.cpp host/opencl/opencl_renderer.cpp
  ${EMBEDDED_KERNELS_CPP})
target_link_libraries(clshade_opencl PUBLIC clshade_mesh clshade_image OpenCL::OpenCL)
target_compile_definitions(clshade_opencl PUBLIC
  CL_HPP_TARGET_OPENCL_VERSION=120 CL_HPP_MINIMUM_OPENCL_VERSION=120 CL_HPP_ENABLE_EXCEPTIONS)

clshade_library(clshade_app host/report.cpp host/check.cpp host/cli.cpp host/mesh_tool_cli.cpp host/batch_cli.cpp
  host/vertex_layout.cpp host/mesh_shading.cpp host/mesh_writer.cpp host/mesh_tool.cpp)
target_link_libraries(clshade_app PUBLIC clshade_reference clshade_opencl CLI11::CLI11)
# clshade batch (README "Batch renders").
target_sources(clshade_app PRIVATE host/batch_manifest.cpp host/batch_plan.cpp host/batch_shard.cpp host/geometry_cache.cpp host/batch_outputs.cpp host/batch_runner.cpp host/batch_progress.cpp host/batch_summary.cpp host/contact_sheet.cpp)
# clshade bench (README "Benchmarks").
target_sources(clshade_app PRIVATE host/bench_suite.cpp host/bench_runner.cpp host/bench_results.cpp host/bench_cli.cpp
  host/subprocess.cpp)

add_executable(clshade host/main.cpp)
target_link_libraries(clshade PRIVATE clshade_app)
set_target_properties(clshade PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# Loop subdivision for the benchmark's scaling series (tools/bench.sh).
add_executable(clshade_subdivide tools/subdivide/subdivide_mesh.cpp)
target_link_libraries(clshade_subdivide PRIVATE clshade_mesh CLI11::CLI11)
set_target_properties(clshade_subdivide PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

if(CLSHADE_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# The llvmpipe peer (tools/peer/, README "The llvmpipe peer"): built where
# EGL and libOpenGL are found, else skipped with a status message.
add_subdirectory(tools/peer)
