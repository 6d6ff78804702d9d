corniche_add_test(NAME client_script_test SOURCES script_test.cpp LIBS corniche_client
  LABELS client TIMEOUT 60)

# Scripted scenarios run as a user would: corniche-server plus `corniche run SCRIPT.yaml`.
# Each uses its own DDS domain on loopback. Registered only when the server is built.
if(TARGET corniche-server)
  set(_bin ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
  set(_dir ${CMAKE_CURRENT_SOURCE_DIR})
  # commands, validation and rejections, replies, pause/resume/step, reset on the standing robot
  add_test(NAME client_scenario_commands_standing
    COMMAND ${_dir}/run_scenario.sh ${_bin} 71 ${_dir}/scenarios/commands_standing.yaml
            --scene flat --clock stepped --controller hold)
  # a journal replay of a session with edits and resets ends on the same state, bit for bit
  add_test(NAME client_scenario_replay
    COMMAND ${_dir}/replay.sh ${_bin} 72 ${_dir}/scenarios/replay_session.yaml
            --scene flat --clock stepped --controller hold)
  set_tests_properties(client_scenario_commands_standing client_scenario_replay PROPERTIES
    LABELS "client;dds;scenario" TIMEOUT 300)
endif()

# Closed-loop scenarios: they need the whole-body controller to walk and pick up, which it does
# not do yet (control/wholebody/controller.cpp is a posture-holding stub). Registered DISABLED
# so they are listed but not run; enable them (remove DISABLED) once `corniche-server
# --until-done --scene flat` completes.
if(TARGET corniche-server)
  add_test(NAME client_scenario_walk_flat_moved_stance
    COMMAND ${_dir}/run_scenario.sh ${_bin} 73 ${_dir}/scenarios/walk_flat_moved_stance.yaml
            --scene flat --clock fast)
  add_test(NAME client_scenario_bad_commands_walking
    COMMAND ${_dir}/run_scenario.sh ${_bin} 74 ${_dir}/scenarios/bad_commands_walking.yaml
            --scene flat --clock fast)
  add_test(NAME client_scenario_carry_pickup
    COMMAND ${_dir}/run_scenario.sh ${_bin} 75 ${_dir}/scenarios/carry_pickup.yaml
            --scene carry --clock fast)
  set_tests_properties(client_scenario_walk_flat_moved_stance client_scenario_bad_commands_walking
    client_scenario_carry_pickup PROPERTIES LABELS "client;dds;scenario;closed_loop" TIMEOUT 1200
    DISABLED TRUE)
endif()
