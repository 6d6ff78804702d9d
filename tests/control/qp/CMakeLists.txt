corniche_add_test(NAME qp_solver_test SOURCES solver_test.cpp LIBS corniche_qp LABELS unit)
