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

# Closed-loop scenarios with the whole-body controller (control/wholebody/controller.hpp).
if(TARGET corniche-server)
  # bad stance edits and a bad pickup are rejected with their codes while the robot walks `flat`,
  # the sequence is unchanged (revision 0) and the walk completes
  add_test(NAME client_scenario_bad_commands_walking
    COMMAND ${_dir}/run_scenario.sh ${_bin} 74 ${_dir}/scenarios/bad_commands_walking.yaml
            --scene flat --clock fast --controller wholebody)
  set_tests_properties(client_scenario_bad_commands_walking PROPERTIES
    LABELS "client;dds;scenario;closed_loop" TIMEOUT 300)
  # the left foot of the last stance moved mid-walk: it moves in every stance holding that
  # placement (from the one that makes it), and the robot ends on the edited stance
  add_test(NAME client_scenario_walk_flat_moved_stance
    COMMAND ${_dir}/run_scenario.sh ${_bin} 73 ${_dir}/scenarios/walk_flat_moved_stance.yaml
            --scene flat --clock fast --controller wholebody)
  # the end of the walk rewritten with delete + insert (the robot ends on the inserted stance),
  # after an update the preview cannot plan is rejected with the preview's reason
  add_test(NAME client_scenario_walk_flat_insert_delete
    COMMAND ${_dir}/run_scenario.sh ${_bin} 88 ${_dir}/scenarios/walk_flat_insert_delete.yaml
            --scene flat --clock fast --controller wholebody)
  set_tests_properties(client_scenario_walk_flat_moved_stance
    client_scenario_walk_flat_insert_delete PROPERTIES
    LABELS "client;dds;scenario;closed_loop" TIMEOUT 600)
  # a pickup on command in `carry` (an unknown object refused, the box picked, held, released)
  add_test(NAME client_scenario_carry_pickup
    COMMAND ${_dir}/run_scenario.sh ${_bin} 75 ${_dir}/scenarios/carry_pickup.yaml
            --scene carry --clock fast --controller wholebody)
  set_tests_properties(client_scenario_carry_pickup
    PROPERTIES LABELS "client;dds;scenario;closed_loop" TIMEOUT 1200)
endif()
