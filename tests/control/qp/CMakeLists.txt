corniche_add_test(NAME qp_solver_test SOURCES solver_test.cpp LIBS corniche_qp LABELS unit)
corniche_add_test(NAME qp_working_set_test SOURCES working_set_test.cpp LIBS corniche_qp
                  LABELS unit)
corniche_add_test(NAME qp_qps_test SOURCES qps_test.cpp LIBS corniche_qp LABELS unit)
corniche_add_test(NAME qp_no_allocation_test SOURCES no_allocation_test.cpp
                  LIBS corniche_qp corniche_test_allocation
                  LABELS unit)
corniche_add_test(NAME qp_tool_test SOURCES tool_test.cpp LABELS unit)
target_compile_definitions(qp_tool_test PRIVATE CORNICHE_QP_TOOL="$<TARGET_FILE:corniche-qp>")
add_dependencies(qp_tool_test corniche-qp)
if(TARGET corniche_qp_reference)
  corniche_add_test(NAME qp_ipopt_crosscheck_test
                    SOURCES ipopt_crosscheck_test.cpp ${PROJECT_SOURCE_DIR}/bench/control/qp/problems.cpp
                    LIBS corniche_qp_reference LABELS unit)
endif()
corniche_add_test(NAME qp_condensed_factor_test SOURCES condensed_factor_test.cpp LIBS corniche_qp
                  LABELS unit)
corniche_add_test(NAME qp_block_structure_test SOURCES block_structure_test.cpp LIBS corniche_qp
                  LABELS unit)
