# Offscreen rendering: one Renderer interface, OSMesa and EGL-surfaceless backends, JPEG.
# The common GL code calls GL through function pointers looked up from the current context,
# so neither libGL nor libOpenGL is linked: libOSMesa and libEGL can share one binary.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
find_package(libjpeg-turbo CONFIG REQUIRED)
find_package(assimp CONFIG REQUIRED)

add_library(corniche_render_osmesa STATIC osmesa_context.cpp)
corniche_target_defaults(corniche_render_osmesa)
target_include_directories(corniche_render_osmesa PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(corniche_render_osmesa PUBLIC Eigen3::Eigen PRIVATE PkgConfig::OSMESA)

add_library(corniche_render_egl STATIC egl_context.cpp)
corniche_target_defaults(corniche_render_egl)
target_include_directories(corniche_render_egl PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(corniche_render_egl PUBLIC Eigen3::Eigen PRIVATE PkgConfig::EGL)

add_library(corniche_render STATIC
  camera.cpp gl_api.cpp gl_renderer.cpp primitives.cpp mesh_loader.cpp jpeg.cpp)
corniche_target_defaults(corniche_render)
target_include_directories(corniche_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(corniche_render
  PUBLIC Eigen3::Eigen
  PRIVATE corniche_render_osmesa corniche_render_egl libjpeg-turbo::turbojpeg assimp::assimp)

# The render thread (renderer + JPEG at a fixed rate).
add_library(corniche_render_loop STATIC render_loop.cpp)
corniche_target_defaults(corniche_render_loop)
target_link_libraries(corniche_render_loop PUBLIC corniche_render Threads::Threads)

# The adapter from robot model, scene and snapshot to a DrawList.
add_library(corniche_render_scene STATIC scene_drawer.cpp)
corniche_target_defaults(corniche_render_scene)
target_link_libraries(corniche_render_scene PUBLIC corniche_render corniche_core corniche_model)
