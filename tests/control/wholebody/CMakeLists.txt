corniche_add_test(NAME wholebody_generators_test SOURCES generators_test.cpp
  LIBS corniche_wholebody)
corniche_add_test(NAME wholebody_qp_rigid_body_test SOURCES qp_rigid_body_test.cpp
  LIBS corniche_wholebody)
corniche_add_test(NAME wholebody_controller_test SOURCES wholebody_controller_test.cpp
  LIBS corniche_wholebody)
corniche_add_test(NAME wholebody_posture_test SOURCES posture_test.cpp LIBS corniche_wholebody)
corniche_add_test(NAME wholebody_collision_test SOURCES collision_test.cpp LIBS corniche_wholebody)
# The closed-loop damper test needs the hook in WholeBodyController (set_collision_environment,
# requested from rtf in /work/coord/requests.md): registered once the header has it.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/control/wholebody/wholebody_controller.hpp)
file(STRINGS ${PROJECT_SOURCE_DIR}/control/wholebody/wholebody_controller.hpp
  collision_hook REGEX "set_collision_environment")
if(TARGET corniche_sim AND collision_hook)
  corniche_add_test(NAME wholebody_collision_closed_loop_test
    SOURCES collision_closed_loop_test.cpp LIBS corniche_wholebody corniche_sim
    LABELS closed_loop TIMEOUT 600)
endif()
