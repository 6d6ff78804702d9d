# The scene model: pure data + YAML parser (no physics). Read by preview, whole-body, server.
find_package(yaml-cpp REQUIRED)
add_library(corniche_scene STATIC parse.cpp walk.cpp geometry.cpp yaml_reader.cpp)
corniche_target_defaults(corniche_scene)
target_include_directories(corniche_scene PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(corniche_scene PUBLIC Eigen3::Eigen PRIVATE yaml-cpp)
target_compile_definitions(corniche_scene PRIVATE CORNICHE_REPO_DIR="${PROJECT_SOURCE_DIR}")
