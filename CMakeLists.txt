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
  target_link_libraries(fuzz_mesh_loader PRIVATE clshade_geometry)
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

# One library per stage, in pipeline order; each folder of host/ is one
# library (docs/architecture.md).
add_subdirectory(host)

add_executable(clshade host/app/main.cpp)
target_link_libraries(clshade PRIVATE clshade_app)
set_target_properties(clshade PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The start-up floor (tools/bench_startup.sh): an empty main with clshade's
# link line; --no-as-needed keeps every shared library clshade loads.
add_executable(clshade_empty_main tools/startup/empty_main.cpp)
target_link_libraries(clshade_empty_main PRIVATE -Wl,--no-as-needed clshade_app)
set_target_properties(clshade_empty_main PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# Loop subdivision for the benchmark's scaling series (tools/bench.sh).
add_executable(clshade_subdivide tools/subdivide/subdivide_mesh.cpp)
target_link_libraries(clshade_subdivide PRIVATE clshade_geometry CLI11::CLI11)
set_target_properties(clshade_subdivide PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# Pixel-exact image comparison for tools/compare_builds.sh.
add_executable(clshade_image_diff tools/image_diff/image_diff.cpp)
target_link_libraries(clshade_image_diff PRIVATE PkgConfig::OIIO)
set_target_properties(clshade_image_diff PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

if(CLSHADE_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# The llvmpipe peer (tools/peer/, tools/peer/README.md): built where
# EGL and libOpenGL are found, else skipped with a status message.
add_subdirectory(tools/peer)
