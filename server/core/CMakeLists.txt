# The simulation loop, snapshots, the command queue with validation and replies, the journal,
# clock modes, and the corniche-server executable.
find_package(nlohmann_json REQUIRED)

add_library(corniche_core STATIC
  snapshot.cpp command.cpp command_json.cpp event.cpp stance_edit.cpp hold_brain.cpp journal.cpp
  loop.cpp)
corniche_target_defaults(corniche_core)
target_include_directories(corniche_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(corniche_core PUBLIC corniche_scene nlohmann_json::nlohmann_json Eigen3::Eigen
  Threads::Threads)
