corniche_add_bench(NAME wholebody_bench SOURCES wholebody_bench.cpp LIBS corniche_wholebody)
corniche_add_bench(NAME collision_bench SOURCES collision_bench.cpp LIBS corniche_wholebody)
# The whole-body QP replayed on the carry scene's real held states: carry_qp_record runs the
# closed loop and records them (CORNICHE_CARRY_FILE), carry_qp_bench replays a recording.
corniche_add_bench(NAME carry_qp_bench SOURCES carry_qp_bench.cpp LIBS corniche_wholebody)
if(TARGET corniche_core_worlds)
  corniche_add_bench(NAME carry_qp_record SOURCES carry_qp_bench.cpp LIBS corniche_core_worlds)
  target_compile_definitions(carry_qp_record PRIVATE CORNICHE_CARRY_RECORD)
endif()
