corniche_add_bench(NAME bench_sim SOURCES step_bench.cpp LIBS corniche_sim)
