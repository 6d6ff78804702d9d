# Stances, contacts, timing heuristic (eq. 17) and swing trajectories (eq. 16). Eigen only,
# plus the scene's plain data for stances_from_scene.
add_library(corniche_stance STATIC contact.cpp timing.cpp swing.cpp sequence.cpp from_scene.cpp
                                   approach.cpp)
corniche_target_defaults(corniche_stance)
target_include_directories(corniche_stance PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(corniche_stance PUBLIC Eigen3::Eigen corniche_scene)

# The robot side (surfaces, mass, initial CoM from the model): separate so that the stance
# logic itself does not need the robot model.
add_library(corniche_stance_robot STATIC from_robot.cpp)
corniche_target_defaults(corniche_stance_robot)
target_link_libraries(corniche_stance_robot PUBLIC corniche_stance corniche_model)
