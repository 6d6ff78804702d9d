# The thin DDS client `corniche` and its scenario-script runner (links proto only: no control,
# Bullet or GL).
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(yaml-cpp REQUIRED)

add_library(corniche_client STATIC session.cpp command_spec.cpp script.cpp)
corniche_target_defaults(corniche_client)
target_include_directories(corniche_client PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(corniche_client PUBLIC corniche_proto yaml-cpp Threads::Threads)

add_executable(corniche main.cpp)
corniche_target_defaults(corniche)
target_link_libraries(corniche PRIVATE corniche_client CLI11::CLI11 nlohmann_json::nlohmann_json)
