# The multi-contact model preview controller (Sections II, III-C, IV). Eigen + control/qp +
# control/stance; no model, physics, DDS, GL or HTTP.
add_library(corniche_preview STATIC schedule.cpp grid.cpp flywheel.cpp condense.cpp rows.cpp
  static_check.cpp plan.cpp controller.cpp replan_start.cpp)
corniche_target_defaults(corniche_preview)
target_include_directories(corniche_preview PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(corniche_preview PUBLIC Eigen3::Eigen corniche_qp corniche_stance)

# corniche-preview: open-loop plan of a scene (links the robot model and the scene parser).
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
add_executable(corniche-preview tools/corniche_preview.cpp)
corniche_target_defaults(corniche-preview)
target_link_libraries(corniche-preview PRIVATE corniche_preview corniche_stance_robot CLI11::CLI11
                      nlohmann_json::nlohmann_json)
