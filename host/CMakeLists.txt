# The host libraries, one per folder, in the order a frame flows through them:
#   base → scene → geometry → image → reference → opencl → backend → verify → app
# (geometry links image for the height maps of displacement; image needs
# nothing of geometry)
# (docs/architecture.md). Includes are written from host/ ("scene/scene.h"),
# so every #include names the stage it reaches into.
function(clshade_library name)
  add_library(${name} STATIC ${ARGN})
  target_include_directories(${name} PUBLIC ${CMAKE_SOURCE_DIR}/host ${CMAKE_SOURCE_DIR})
  target_compile_options(${name} PRIVATE -Wall -Wextra)
endfunction()

# Errors, atomic files, strict JSON, timing, subprocesses.
clshade_library(clshade_base base/errors.cpp base/atomic_file.cpp base/strict_json.cpp base/json_field.cpp base/subprocess.cpp)
find_package(Threads REQUIRED)
target_link_libraries(clshade_base PUBLIC nlohmann_json::nlohmann_json fmt::fmt glm::glm Threads::Threads)
target_compile_definitions(clshade_base PUBLIC GLM_FORCE_XYZW_ONLY)

# The scene file (SPEC §9) and the camera (SPEC §1).
clshade_library(clshade_scene scene/scene.cpp scene/loader.cpp scene/camera.cpp)
target_link_libraries(clshade_scene PUBLIC clshade_base glm::glm)
target_compile_definitions(clshade_scene PUBLIC GLM_FORCE_XYZW_ONLY)

# Meshes → draw geometry: loading, primitives, normals, triangulation (SPEC §3, §4).
clshade_library(clshade_geometry geometry/mesh_loader.cpp geometry/mesh_importer.cpp geometry/off_reader.cpp
  geometry/prescan.cpp geometry/ply_reader.cpp geometry/primitives.cpp geometry/normals.cpp
  geometry/triangulate.cpp geometry/ply_fast_path.cpp geometry/face_list_normals.cpp geometry/float_weld.cpp geometry/uv_mapping.cpp geometry/displacement.cpp geometry/details.cpp geometry/scene_geometry.cpp)
# Displacement (SPEC §6) reads its height map through image/texture_file.h.
target_link_libraries(clshade_geometry PUBLIC clshade_scene clshade_image OpenMeshCore OpenMeshTools)
# OpenMesh's headers need M_PI and friends.
target_compile_definitions(clshade_geometry PUBLIC _USE_MATH_DEFINES)

# Linear images, the output mapping and encoding (SPEC §2), image files.
# Texture and height-map files and their level-0 sampler (SPEC §5, §6).
# PNG output is written with libpng; everything else goes through
# OpenImageIO in libclshade_oiio.so, opened with dlopen on first use
# (image/oiio_module.h: linking OpenImageIO costs every process its ~260
# libraries at start-up, docs/performance.md "Start-up").
clshade_library(clshade_image image/image.cpp image/image_io.cpp image/png_file.cpp image/oiio.cpp
  image/texture_file.cpp image/texture_image.cpp image/texture_image_cache.cpp image/texel_sampler.cpp)
find_package(PNG REQUIRED)
target_link_libraries(clshade_image PUBLIC clshade_scene PRIVATE PNG::PNG ${CMAKE_DL_LIBS})
target_compile_definitions(clshade_image PRIVATE CLSHADE_MODULE_DIR="${CMAKE_BINARY_DIR}")
add_library(clshade_oiio MODULE image/oiio_module.cpp)
target_include_directories(clshade_oiio PRIVATE ${CMAKE_SOURCE_DIR}/host)
target_compile_options(clshade_oiio PRIVATE -Wall -Wextra -fvisibility=hidden)
target_link_libraries(clshade_oiio PRIVATE PkgConfig::OIIO)
set_target_properties(clshade_oiio PROPERTIES PREFIX "lib" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
add_dependencies(clshade_image clshade_oiio)

# The host reference backend: scan lines and the equation in double.
clshade_library(clshade_reference reference/illumination.cpp reference/scanline.cpp reference/renderer.cpp
  reference/shadow_rays.cpp reference/scanline_shadows.cpp reference/compositing.cpp reference/layer_lists.cpp
  reference/mip_pyramid.cpp reference/texture_sampler.cpp reference/texture_lod.cpp reference/solid_noise.cpp
  reference/bump.cpp reference/surface_detail.cpp reference/details.cpp)
target_link_libraries(clshade_reference PUBLIC clshade_geometry clshade_image)

# Kernels are embedded in the binary: includes are inlined on the host with
# #line markers (PoCL's -I handling is unreliable), so the program cache key is
# exactly the bytes that get built.
set(CLSHADE_KERNELS
  kernels/clshade_types.h
  kernels/width_begin.h
  kernels/width_end.h
  kernels/shading_terms.h
  kernels/probe_terms.h
  kernels/lighting.cl
  kernels/vertex_stage.cl
  kernels/polygon_stage.cl
  kernels/setup.cl
  kernels/raster.cl
  kernels/texture_lanes.h
  kernels/texture_sampling.h
  kernels/texture_coords.h
  kernels/bump.h
  kernels/solid_lanes.h
  kernels/solid_noise.h
  kernels/solid_point.h
  kernels/texture_stage_x8.h
  kernels/surface_textures.h
  kernels/shade.cl
  kernels/shade_x8.cl
  kernels/output.cl
  kernels/shadow_bvh_types.h
  kernels/ray_triangle.h
  kernels/shadow_packet.h
  kernels/shadow_raycast.cl
  kernels/shadow_types.h
  kernels/shadow_volumes.cl
  kernels/detail_types.h
  kernels/details.cl
  kernels/layer_types.h
  kernels/layer_capture.h
  kernels/layers.cl
  kernels/screen_door.h
  kernels/screen_door.cl
  kernels/probes.cl
  kernels/texture_probes.cl
  kernels/machine_probe.cl
)
set(EMBEDDED_KERNELS_CPP ${CMAKE_BINARY_DIR}/embedded_kernels.cpp)
string(REPLACE ";" "|" CLSHADE_KERNELS_ARG "${CLSHADE_KERNELS}")
list(TRANSFORM CLSHADE_KERNELS PREPEND ${CMAKE_SOURCE_DIR}/ OUTPUT_VARIABLE CLSHADE_KERNEL_PATHS)
add_custom_command(
  OUTPUT ${EMBEDDED_KERNELS_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${EMBEDDED_KERNELS_CPP} -DSRC_DIR=${CMAKE_SOURCE_DIR}
          "-DFILES=${CLSHADE_KERNELS_ARG}" -P ${CMAKE_SOURCE_DIR}/tools/embed_kernels.cmake
  DEPENDS ${CLSHADE_KERNEL_PATHS} ${CMAKE_SOURCE_DIR}/tools/embed_kernels.cmake
  COMMENT "Embedding OpenCL kernels" VERBATIM)

# The OpenCL backend: runtime, program cache, specialisation (Features),
# records, the scene on the device, the frame's buffers, the raster stream,
# one file per pass (named after its kernel file) and the renderer.
clshade_library(clshade_opencl opencl/runtime.cpp opencl/program_cache.cpp
  opencl/kernel_source.cpp opencl/specialisation.cpp opencl/device_records.cpp opencl/detail_copies.cpp opencl/device_scene.cpp
  opencl/frame_buffers.cpp opencl/raster_stream.cpp opencl/tile_record.cpp opencl/machine_probe.cpp opencl/shadow_bvh.cpp opencl/shadow_geometry.cpp
  opencl/layer_records.cpp opencl/passes/layers.cpp opencl/passes/screen_door.cpp
  opencl/passes/pass.cpp opencl/passes/vertex_stage.cpp opencl/passes/polygon_stage.cpp opencl/passes/setup.cpp
  opencl/passes/tile_offsets.cpp opencl/passes/raster.cpp opencl/passes/details.cpp opencl/passes/shade.cpp opencl/passes/output.cpp
  opencl/passes/readback.cpp opencl/passes/shadow_volumes.cpp opencl/passes/shadow_raycast.cpp
  opencl/renderer.cpp opencl/vertex_shader.cpp opencl/device_textures.cpp opencl/texel_store.cpp
  ${EMBEDDED_KERNELS_CPP})
target_link_libraries(clshade_opencl PUBLIC clshade_geometry clshade_image OpenCL::OpenCL)
target_compile_definitions(clshade_opencl PUBLIC
  CL_HPP_TARGET_OPENCL_VERSION=120 CL_HPP_MINIMUM_OPENCL_VERSION=120 CL_HPP_ENABLE_EXCEPTIONS)

# The one interface the commands render through (backend/backend.h): the
# OpenCL kernels or the host reference, chosen by name.
clshade_library(clshade_backend backend/backend.cpp backend/opencl_backend.cpp backend/host_backend.cpp)
target_link_libraries(clshade_backend PUBLIC clshade_reference clshade_opencl)

# An image against the reference: metrics, discontinuity masks, `clshade check`.
clshade_library(clshade_verify verify/compare.cpp verify/reference_comparison.cpp verify/check.cpp)
target_link_libraries(clshade_verify PUBLIC clshade_backend)

# The commands: render and check (cli), batch, bench, mesh.
clshade_library(clshade_app app/cli.cpp app/kernel_helper.cpp app/report.cpp)
target_link_libraries(clshade_app PUBLIC clshade_verify CLI11::CLI11)
# clshade batch (docs/batch.md).
target_sources(clshade_app PRIVATE app/batch/batch_command.cpp app/batch/manifest.cpp app/batch/plan.cpp
  app/batch/shard.cpp app/batch/geometry_cache.cpp app/batch/outputs.cpp app/batch/runner.cpp
  app/batch/progress.cpp app/batch/summary.cpp app/batch/contact_sheet.cpp)
# clshade bench (docs/performance.md).
target_sources(clshade_app PRIVATE app/bench/bench_command.cpp app/bench/suite.cpp app/bench/runner.cpp
  app/bench/results.cpp app/bench/floors.cpp)
# clshade mesh (docs/meshtool.md).
target_sources(clshade_app PRIVATE app/meshtool/mesh_command.cpp app/meshtool/tool.cpp app/meshtool/shading.cpp
  app/meshtool/vertex_layout.cpp app/meshtool/vertex_shadows.cpp app/meshtool/vertex_textures.cpp
  app/meshtool/writer.cpp)
