# corniche_model: Corniche's rigid-body dynamics (URDF loading, kinematics, Jacobians, CRBA,
# RNEA, ABA, CoM, centroidal momentum) and the robot description loader.
find_package(urdfdom REQUIRED)
find_package(yaml-cpp REQUIRED)

add_library(corniche_model
  all_terms.cpp
  center_of_mass.cpp
  centroidal.cpp
  configuration.cpp
  crba.cpp
  data.cpp
  forward_dynamics.cpp
  jacobian.cpp
  kinematics.cpp
  model.cpp
  rnea.cpp
  robot_description.cpp
  urdf.cpp)
corniche_target_defaults(corniche_model)
target_include_directories(corniche_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(corniche_model PUBLIC Eigen3::Eigen PRIVATE urdfdom::urdfdom_model yaml-cpp)
