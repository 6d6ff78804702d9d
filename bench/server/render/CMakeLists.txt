corniche_add_bench(NAME render_bench SOURCES render_bench.cpp
  LIBS corniche_render_scene corniche_model)
