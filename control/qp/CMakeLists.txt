# Dense convex QP solver: pure C++ and Eigen, no other dependency.
add_library(corniche_qp
  problem.cpp
  kkt.cpp
  solver.cpp
  condensed_factor.cpp
  detail/blocks.cpp
  detail/cholesky.cpp
  detail/gram_ldl.cpp
  detail/rows.cpp
  qps.cpp)
corniche_target_defaults(corniche_qp)
target_include_directories(corniche_qp PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(corniche_qp PUBLIC Eigen3::Eigen)

add_executable(corniche-qp tools/corniche_qp.cpp)
corniche_target_defaults(corniche-qp)
target_link_libraries(corniche-qp PRIVATE corniche_qp)


# IPOPT adapter for tests and benchmarks only: the server never links it.
if(IPOPT_FOUND)
  add_library(corniche_qp_reference reference/ipopt_reference.cpp)
  corniche_target_defaults(corniche_qp_reference)
  target_link_libraries(corniche_qp_reference PUBLIC corniche_qp PRIVATE PkgConfig::IPOPT)
endif()
