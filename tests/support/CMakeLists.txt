# Shared test utilities. corniche_test_allocation interposes malloc for the binary that links it:
# link it only into the test binaries that check "no allocation".
add_library(corniche_test_allocation STATIC allocation_counter.cpp)
corniche_target_defaults(corniche_test_allocation)
target_include_directories(corniche_test_allocation PUBLIC ${PROJECT_SOURCE_DIR})
