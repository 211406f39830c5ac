# What the llvmpipe peer needs, found through pkg-config: EGL (headless
# contexts on Mesa's surfaceless platform) and libOpenGL (libglvnd's OpenGL
# without GLX, which exports the core 4.5 entry points). Included by
# tools/peer/CMakeLists.txt and tests/CMakeLists.txt, so the peer and its
# test are built on the same condition. Sets CLSHADE_PEER_GL_FOUND.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CLSHADE_PEER_GL QUIET IMPORTED_TARGET egl opengl)
if(CLSHADE_PEER_GL_FOUND)
  # glcorearb.h (libgl-dev) holds the core-profile prototypes.
  find_path(CLSHADE_PEER_GLCOREARB GL/glcorearb.h HINTS ${CLSHADE_PEER_GL_INCLUDE_DIRS})
  if(NOT CLSHADE_PEER_GLCOREARB)
    set(CLSHADE_PEER_GL_FOUND FALSE)
  endif()
endif()
