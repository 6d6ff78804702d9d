# The DDS bridge of the server: snapshots, stances, plan and events out; commands in, replies out.
find_package(spdlog REQUIRED)
add_library(corniche_dds STATIC convert.cpp bridge.cpp)
corniche_target_defaults(corniche_dds)
target_include_directories(corniche_dds PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(corniche_dds PUBLIC corniche_proto corniche_core PRIVATE spdlog::spdlog)
