# The whole closed loop (server/core's Loop, Bullet plant, whole-body brain), fast clock.
if(TARGET corniche_core_worlds)
  corniche_add_bench(NAME closed_loop_bench SOURCES closed_loop_bench.cpp LIBS corniche_core_worlds)
endif()
