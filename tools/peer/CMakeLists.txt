# The llvmpipe peer (tools/peer/README.md): the same scene drawn with
# OpenGL 4.5 on Mesa's llvmpipe, timed and checked against the reference.
# Built only where EGL and libOpenGL are found.
include(${CMAKE_CURRENT_SOURCE_DIR}/find_gl.cmake)
if(NOT CLSHADE_PEER_GL_FOUND)
  message(STATUS "llvmpipe peer: skipped (needs pkg-config modules egl and opengl and GL/glcorearb.h: "
                 "apt-get install libegl-dev libopengl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri)")
  return()
endif()
message(STATUS "llvmpipe peer: building ${CMAKE_BINARY_DIR}/llvmpipe_peer (EGL ${CLSHADE_PEER_GL_egl_VERSION})")

# The GLSL files are embedded like the kernels are, by the same script.
set(CLSHADE_PEER_SHADERS
  shaders/frame.glsl shaders/lighting.glsl shaders/output.glsl shaders/surface_detail.glsl
  shaders/surface.vert shaders/surface.geom shaders/surface.frag shaders/surface_id.frag
  shaders/fullscreen.vert shaders/map_encode.frag shaders/layer_composite.frag shaders/image_max.comp
  shaders/shadow_volume.vert shaders/shadow_volume.geom shaders/shadow_volume.frag)
set(peer_embedded ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp)
list(TRANSFORM CLSHADE_PEER_SHADERS PREPEND tools/peer/ OUTPUT_VARIABLE peer_shader_paths)
string(REPLACE ";" "|" peer_shader_arg "${peer_shader_paths}")
add_custom_command(
  OUTPUT ${peer_embedded}
  COMMAND ${CMAKE_COMMAND} -DOUT=${peer_embedded} -DSRC_DIR=${CMAKE_SOURCE_DIR}
          "-DFILES=${peer_shader_arg}" -P ${CMAKE_SOURCE_DIR}/tools/embed_kernels.cmake
  DEPENDS ${CLSHADE_PEER_SHADERS} ${CMAKE_SOURCE_DIR}/tools/embed_kernels.cmake
  COMMENT "Embedding the llvmpipe peer's GLSL" VERBATIM)

add_executable(llvmpipe_peer
  peer_main.cpp egl_context.cpp gl_program.cpp shader_source.cpp gl_scene.cpp gl_surface_detail.cpp gl_transparency.cpp gl_renderer.cpp
  peer_reference.cpp peer_report.cpp shadow_volumes.cpp shadow_ray_test.cpp shadow_check.cpp ${peer_embedded})
target_compile_options(llvmpipe_peer PRIVATE -Wall -Wextra)
target_compile_definitions(llvmpipe_peer PRIVATE GL_GLEXT_PROTOTYPES EGL_EGLEXT_PROTOTYPES)
target_link_libraries(llvmpipe_peer PRIVATE clshade_verify clshade_reference clshade_image clshade_geometry clshade_scene
  CLI11::CLI11 PkgConfig::CLSHADE_PEER_GL)
set_target_properties(llvmpipe_peer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
