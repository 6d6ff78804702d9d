# The Bullet simulation (double precision): robot from control/model, scene from control/scene.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
find_package(assimp REQUIRED)
add_library(corniche_sim STATIC
  world.cpp initial_state.cpp bullet_robot.cpp shapes.cpp environment.cpp contact_sensing.cpp
  contact_solver.cpp contact_iterations.cpp near_phase.cpp joint_limits.cpp joint_space_inertia.cpp)
corniche_target_defaults(corniche_sim)
target_include_directories(corniche_sim PUBLIC ${PROJECT_SOURCE_DIR})
# Bullet is PUBLIC only for the internal headers (bullet_robot.hpp) that tests use; world.hpp
# itself includes no Bullet header.
target_link_libraries(corniche_sim PUBLIC corniche_model corniche_scene PkgConfig::BULLET
  PRIVATE assimp::assimp)
