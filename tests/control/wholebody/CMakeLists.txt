corniche_add_test(NAME wholebody_generators_test SOURCES generators_test.cpp
  LIBS corniche_wholebody)
corniche_add_test(NAME wholebody_qp_rigid_body_test SOURCES qp_rigid_body_test.cpp
  LIBS corniche_wholebody)
corniche_add_test(NAME wholebody_controller_test SOURCES wholebody_controller_test.cpp
  LIBS corniche_wholebody)
