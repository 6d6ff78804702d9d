# Browser test of web/ in headless Chromium (playwright-core from `npm ci --prefix tests/web`,
# run by scripts/install-deps). Against corniche-server --scene carry when it is built and the
# scene exists, else against a test server with a synthetic simulation.
add_executable(viewer_test_server viewer_test_server.cpp)
corniche_target_defaults(viewer_test_server)
target_link_libraries(viewer_test_server PRIVATE corniche_http_render corniche_http_testing)

find_program(NODE_EXECUTABLE node)
if(NODE_EXECUTABLE)
  set(_server --server $<TARGET_FILE:viewer_test_server> --web-root ${PROJECT_SOURCE_DIR}/web)
  if(TARGET corniche-server AND EXISTS ${PROJECT_SOURCE_DIR}/assets/scenes/carry.yaml)
    list(APPEND _server --corniche-server $<TARGET_FILE:corniche-server>)
  endif()
  add_test(NAME web_viewer
    COMMAND ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/viewer.test.mjs ${_server}
            --screenshot ${CMAKE_CURRENT_BINARY_DIR}/viewer.png
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(web_viewer PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 180 LABELS web)
endif()
