# control/model tests: finite differences, identities between algorithms, Mistral's design.
corniche_add_test(NAME model_test
  SOURCES
    allocation_test.cpp
    centroidal_test.cpp
    configuration_test.cpp
    dynamics_test.cpp
    jacobian_test.cpp
    robot_description_test.cpp
    urdf_test.cpp
  LIBS corniche_model corniche_test_allocation)
