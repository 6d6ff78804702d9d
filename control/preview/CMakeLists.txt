# The multi-contact model preview controller (Sections II, III-C, IV). Eigen + control/qp +
# control/stance; no model, physics, DDS, GL or HTTP.
add_library(corniche_preview STATIC schedule.cpp grid.cpp flywheel.cpp condense.cpp plan.cpp
  controller.cpp)
corniche_target_defaults(corniche_preview)
target_include_directories(corniche_preview PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(corniche_preview PUBLIC Eigen3::Eigen corniche_qp corniche_stance)
