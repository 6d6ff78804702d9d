corniche_add_test(NAME server_core_test
  SOURCES command_test.cpp stance_edit_test.cpp loop_test.cpp
  LIBS corniche_core
  LABELS server TIMEOUT 120)
