corniche_add_test(NAME wholebody_generators_test SOURCES generators_test.cpp
  LIBS corniche_wholebody)
corniche_add_test(NAME wholebody_qp_rigid_body_test SOURCES qp_rigid_body_test.cpp
  LIBS corniche_wholebody)
corniche_add_test(NAME wholebody_controller_test SOURCES wholebody_controller_test.cpp
  LIBS corniche_wholebody)
corniche_add_test(NAME wholebody_posture_test SOURCES posture_test.cpp LIBS corniche_wholebody)
corniche_add_test(NAME wholebody_config_file_test SOURCES config_file_test.cpp
  LIBS corniche_wholebody)
corniche_add_test(NAME wholebody_collision_test SOURCES collision_test.cpp LIBS corniche_wholebody)
if(TARGET corniche_sim)
  corniche_add_test(NAME wholebody_collision_closed_loop_test
    SOURCES collision_closed_loop_test.cpp LIBS corniche_wholebody corniche_sim
    LABELS closed_loop TIMEOUT 600)
endif()
corniche_add_test(NAME wholebody_qp_test SOURCES wholebody_qp_test.cpp LIBS corniche_wholebody)
