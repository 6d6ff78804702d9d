if(TARGET corniche_http_render AND TARGET corniche_http_testing)
  corniche_add_bench(NAME http_bench SOURCES http_bench.cpp
    LIBS corniche_http_render corniche_http_testing)
  # the real server loop's realtime factor with browsers connected (BM_ServerRealtimeFactor)
  if(TARGET corniche_core_worlds)
    target_link_libraries(http_bench PRIVATE corniche_core_worlds)
    target_compile_definitions(http_bench PRIVATE CORNICHE_WITH_WORLDS)
  endif()
endif()
