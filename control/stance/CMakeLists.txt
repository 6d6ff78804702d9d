# Stances, contacts, timing heuristic (eq. 17) and swing trajectories (eq. 16). Eigen only,
# plus the scene's plain data for stances_from_scene.
add_library(corniche_stance STATIC contact.cpp timing.cpp swing.cpp sequence.cpp from_scene.cpp)
corniche_target_defaults(corniche_stance)
target_include_directories(corniche_stance PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(corniche_stance PUBLIC Eigen3::Eigen corniche_scene)
