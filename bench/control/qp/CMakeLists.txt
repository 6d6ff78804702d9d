set(_qp_bench_libs corniche_qp) if (TARGET corniche_qp_reference)
    set(_qp_bench_libs corniche_qp_reference) endif()
        corniche_add_bench(NAME qp_bench SOURCES qp_bench.cpp problems.cpp LIBS ${_qp_bench_libs})
            target_include_directories(qp_bench PRIVATE ${
                PROJECT_SOURCE_DIR}) if (TARGET corniche_qp_reference)
                target_compile_definitions(qp_bench PRIVATE CORNICHE_HAVE_IPOPT) endif()
