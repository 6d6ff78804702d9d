# A stand-in simulation thread shared by the HTTP tests, the browser test server and benches.
add_library(corniche_http_testing STATIC synthetic_sim.cpp)
corniche_target_defaults(corniche_http_testing)
target_link_libraries(corniche_http_testing PUBLIC corniche_core Threads::Threads)

corniche_add_test(NAME http_test
  SOURCES static_files_test.cpp http_server_test.cpp viewer_test.cpp
  LIBS corniche_http corniche_http_testing
  LABELS http)

# render flags/variables of corniche-server: parsing and validation of RenderStreamOptions
if(TARGET corniche_http_render)
  corniche_add_test(NAME http_render_options_test SOURCES render_options_test.cpp
    LIBS corniche_http_render LABELS http)
endif()
# corniche-server refuses a bad render flag at start with the flag and the reason (exit 2)
if(TARGET corniche-server)
  add_test(NAME http_server_bad_render_flag
    COMMAND $<TARGET_FILE:corniche-server> --render-size 10x10 --http 0 --domain 97)
  set_tests_properties(http_server_bad_render_flag PROPERTIES LABELS http TIMEOUT 60
    PASS_REGULAR_EXPRESSION "--render-size=10x10: expected WxH within \\[16, 4096\\]")
endif()
