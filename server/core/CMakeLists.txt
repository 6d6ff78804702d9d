# The simulation loop, snapshots, the command queue with validation and replies, the journal,
# clock modes, and the corniche-server executable.
find_package(nlohmann_json REQUIRED)

add_library(corniche_core STATIC
  snapshot.cpp command.cpp command_json.cpp event.cpp stance_edit.cpp hold_brain.cpp journal.cpp
  loop.cpp report.cpp)
corniche_target_defaults(corniche_core)
target_include_directories(corniche_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(corniche_core PUBLIC corniche_scene nlohmann_json::nlohmann_json Eigen3::Eigen
  Threads::Threads)

# The real worlds: Bullet plant and the whole-body brain (needs server/sim and control/wholebody).
if(TARGET corniche_sim AND TARGET corniche_wholebody)
  add_library(corniche_core_worlds STATIC bullet_plant.cpp controller_config.cpp wholebody_brain.cpp
    world_factory.cpp)
  corniche_target_defaults(corniche_core_worlds)
  target_link_libraries(corniche_core_worlds PUBLIC corniche_core corniche_sim corniche_wholebody)
  if(TARGET corniche_preview)
    target_link_libraries(corniche_core_worlds PUBLIC corniche_preview)
  endif()

  if(TARGET corniche_dds)
    find_package(CLI11 REQUIRED)
    find_package(spdlog REQUIRED)
    add_executable(corniche-server main.cpp)
    corniche_target_defaults(corniche-server)
    target_link_libraries(corniche-server PRIVATE corniche_core_worlds corniche_dds CLI11::CLI11
      spdlog::spdlog)
    target_compile_definitions(corniche-server PRIVATE
      CORNICHE_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets"
      CORNICHE_WEB_DIR="${PROJECT_SOURCE_DIR}/web")
    if(TARGET corniche_http_render)
      target_link_libraries(corniche-server PRIVATE corniche_http_render)
      target_compile_definitions(corniche-server PRIVATE CORNICHE_WITH_HTTP)
    endif()
  endif()
endif()
