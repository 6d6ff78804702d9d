corniche_add_test(NAME server_dds_test
  SOURCES bridge_test.cpp
  LIBS corniche_dds corniche_client
  LABELS server dds TIMEOUT 120)
