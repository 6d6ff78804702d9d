# Shared build conventions for every Corniche target.

# Warnings on, as errors only where the code is ours (never on generated code).
function(corniche_target_defaults target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  target_compile_features(${target} PUBLIC cxx_std_20)
endfunction()

# add_subdirectory() for each listed folder that exists: parts of the layout that
# are not written yet simply are not built.
macro(corniche_add_subdirs)
  foreach(_dir ${ARGN})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_dir}/CMakeLists.txt)
      add_subdirectory(${_dir})
    endif()
  endforeach()
endmacro()

# A GoogleTest executable registered with CTest. Usage:
#   corniche_add_test(NAME qp_solver_test SOURCES a.cpp LIBS corniche_qp [LABELS unit])
function(corniche_add_test)
  cmake_parse_arguments(T "" "NAME;TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  corniche_target_defaults(${T_NAME})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${T_NAME} PRIVATE
    CORNICHE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CORNICHE_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  gtest_discover_tests(${T_NAME} DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS "${T_LABELS}" TIMEOUT "${T_TIMEOUT}")
endfunction()

# A Google Benchmark executable (run by hand, never by CTest).
function(corniche_add_bench)
  cmake_parse_arguments(B "" "NAME" "SOURCES;LIBS" ${ARGN})
  add_executable(${B_NAME} ${B_SOURCES})
  corniche_target_defaults(${B_NAME})
  target_link_libraries(${B_NAME} PRIVATE ${B_LIBS} benchmark::benchmark)
  target_compile_definitions(${B_NAME} PRIVATE
    CORNICHE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CORNICHE_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
endfunction()
