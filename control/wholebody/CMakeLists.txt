# The whole-body QP controller, its tasks and constraints, the posture generator, the
# stance/pickup state machine and the top-level closed-loop controller. Never Bullet here.
find_package(yaml-cpp REQUIRED)
add_library(corniche_wholebody
  collision.cpp
  config_file.cpp
  controller.cpp
  convex_distance.cpp
  generators.cpp
  posture.cpp
  stance_machine.cpp
  wholebody_controller.cpp
  wholebody_qp.cpp)
corniche_target_defaults(corniche_wholebody)
target_include_directories(corniche_wholebody PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(corniche_wholebody PUBLIC corniche_qp corniche_model corniche_scene
  corniche_stance corniche_preview
  Eigen3::Eigen PRIVATE yaml-cpp)
