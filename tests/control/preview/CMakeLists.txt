corniche_add_test(NAME preview_controller_test SOURCES controller_test.cpp LIBS corniche_preview
                  LABELS unit TIMEOUT 120)
corniche_add_test(NAME preview_flywheel_test SOURCES flywheel_test.cpp LIBS corniche_preview
                  LABELS unit TIMEOUT 60)
if(TARGET corniche_qp_reference)
  corniche_add_test(NAME preview_ipopt_test SOURCES ipopt_test.cpp
                    LIBS corniche_preview corniche_qp_reference LABELS unit TIMEOUT 120)
endif()
