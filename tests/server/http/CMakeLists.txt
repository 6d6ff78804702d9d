# A stand-in simulation thread shared by the HTTP tests, the browser test server and benches.
add_library(corniche_http_testing STATIC synthetic_sim.cpp)
corniche_target_defaults(corniche_http_testing)
target_link_libraries(corniche_http_testing PUBLIC corniche_core Threads::Threads)

corniche_add_test(NAME http_test
  SOURCES static_files_test.cpp http_server_test.cpp viewer_test.cpp
  LIBS corniche_http corniche_http_testing
  LABELS http)
