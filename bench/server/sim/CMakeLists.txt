corniche_add_bench(NAME bench_sim SOURCES step_bench.cpp LIBS corniche_sim)
# fixed-length step runs for instruction counts (valgrind --tool=callgrind), see the file
add_executable(sim_step_driver step_driver.cpp)
corniche_target_defaults(sim_step_driver)
target_link_libraries(sim_step_driver PRIVATE corniche_sim)
target_compile_definitions(sim_step_driver PRIVATE CORNICHE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(sim_step_driver PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
