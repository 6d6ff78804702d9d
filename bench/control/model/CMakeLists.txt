corniche_add_bench(NAME model_bench SOURCES model_bench.cpp LIBS corniche_model)
