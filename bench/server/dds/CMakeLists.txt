corniche_add_bench(NAME bench_server_dds SOURCES dds_bench.cpp LIBS corniche_dds corniche_client)
