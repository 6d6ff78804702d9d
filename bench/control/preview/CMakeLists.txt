corniche_add_bench(NAME preview_bench SOURCES preview_bench.cpp LIBS corniche_preview)
