# The browser viewer's server side: civetweb static files + WebSocket (http_server), and the
# viewer protocol over the latest snapshot and the shared command queue (viewer).
find_package(civetweb CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_library(corniche_http STATIC
  http_server.cpp static_files.cpp viewer_json.cpp viewer.cpp)
corniche_target_defaults(corniche_http)
target_include_directories(corniche_http PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(corniche_http
  PUBLIC corniche_core nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE civetweb::civetweb)

# Frames for the viewer: render thread + scene adapter feeding a ViewerService.
if(TARGET corniche_render_scene)
  add_library(corniche_http_render STATIC render_stream.cpp)
  corniche_target_defaults(corniche_http_render)
  target_link_libraries(corniche_http_render PUBLIC corniche_http corniche_render_loop
    corniche_render_scene)
endif()
