if(TARGET corniche_http_render AND TARGET corniche_http_testing)
  corniche_add_bench(NAME http_bench SOURCES http_bench.cpp
    LIBS corniche_http_render corniche_http_testing)
endif()
