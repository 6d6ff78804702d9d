corniche_add_test(NAME server_core_test
  SOURCES command_test.cpp stance_edit_test.cpp loop_test.cpp
  LIBS corniche_core
  LABELS server TIMEOUT 120)

# scene names as the server resolves them (needs the real worlds library)
if(TARGET corniche_core_worlds)
  corniche_add_test(NAME server_core_resolve_scene_test
    SOURCES resolve_scene_test.cpp
    LIBS corniche_core_worlds
    LABELS server TIMEOUT 60)
  # the controller configuration's layers, report and journal fields
  corniche_add_test(NAME server_core_controller_config_test
    SOURCES controller_config_test.cpp
    LIBS corniche_core_worlds
    LABELS server TIMEOUT 60)
endif()

# its own binary: it interposes malloc (tests/support/allocation_counter)
corniche_add_test(NAME server_core_snapshot_pool_test
  SOURCES snapshot_pool_test.cpp
  LIBS corniche_core corniche_test_allocation
  LABELS server TIMEOUT 60)

# corniche-server runs a scene to its end with the whole-body controller, as a user would:
# exit status 0 and the report's acceptance figures (completion, no fall, CoM RMS against the
# preview plan, friction-cone violations), checked by until_done_report.cmake. Each run has its
# own DDS domain on loopback. corniche_add_until_done(NAME SCENE DOMAIN [TIMEOUT s] [DISABLED]
# [ARGS -Dkey=value...]) registers server_core_until_done_<NAME>; ARGS go to the script as they
# are (ROBOT, CONTROLLER, EXTRA_ARGS, EXPECT_*, LZ_CSV: see its header).
function(corniche_add_until_done name)
  cmake_parse_arguments(U "DISABLED" "SCENE;DOMAIN;TIMEOUT" "ARGS" ${ARGN})
  if(NOT U_TIMEOUT)
    set(U_TIMEOUT 300)
  endif()
  set(test server_core_until_done_${name})
  add_test(NAME ${test}
    COMMAND ${CMAKE_COMMAND} -DSERVER=$<TARGET_FILE:corniche-server> -DSCENE=${U_SCENE}
            -DREPORT=${CMAKE_CURRENT_BINARY_DIR}/${name}_report.json -DDOMAIN=${U_DOMAIN}
            -DWORKDIR=${PROJECT_SOURCE_DIR} ${U_ARGS}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/until_done_report.cmake)
  set_tests_properties(${test} PROPERTIES
    LABELS "server;closed_loop" TIMEOUT ${U_TIMEOUT}
    ENVIRONMENT "CYCLONEDDS_URI=<General><Interfaces><NetworkInterface name=\"lo\" multicast=\"true\"/></Interfaces></General>")
  if(U_DISABLED)
    set_tests_properties(${test} PROPERTIES DISABLED TRUE)
  endif()
endfunction()

if(TARGET corniche-server)
  # the flat walk (2 m), with the Fig. 5 CSV checked against the report
  corniche_add_until_done(flat SCENE assets/scenes/flat.yaml DOMAIN 76
    ARGS -DLZ_CSV=${CMAKE_CURRENT_BINARY_DIR}/flat_lz.csv)
  # with a controller file (assets/controller/eq18_1khz.yaml: eq. (18) with torque variables at
  # 1 kHz, not the defaults) and --wbc-period 2 over it: the report records the configuration
  # the layers gave (the flag's period, the file's formulation) and the QP ran every 2 steps
  corniche_add_until_done(flat_controller_file SCENE assets/scenes/flat.yaml DOMAIN 80
    ARGS -DCONTROLLER=assets/controller/eq18_1khz.yaml -DEXTRA_ARGS=--wbc-period$<SEMICOLON>2
         -DEXPECT_WBC_PERIOD=2 -DEXPECT_ELIMINATE_TORQUES=false)
  # in torque mode (--joint-mode torque: Bullet applies the QP's torques, no joint PD; the QP
  # runs every step on the measured state, whatever the configuration says)
  corniche_add_until_done(flat_torque SCENE assets/scenes/flat.yaml DOMAIN 82
    ARGS -DEXTRA_ARGS=--joint-mode$<SEMICOLON>torque -DEXPECT_WBC_PERIOD=1
         -DEXPECT_JOINT_MODE=torque)
  # the paper's corniche (Fig. 3): left hand on the plank while the feet cross the 0.15 m
  # ridge, then off the other end
  corniche_add_until_done(corniche SCENE assets/scenes/corniche.yaml DOMAIN 77 TIMEOUT 600)
  # the paper's carry (Fig. 4): the 2 kg box taken from its pedestal with both hands, lifted,
  # then carried over a stair step, a slope and a landing; also writes the Fig. 5 CSV (L̇z
  # whole-body vs preview) to carry_lz.csv
  corniche_add_until_done(carry SCENE assets/scenes/carry.yaml DOMAIN 78 TIMEOUT 600
    ARGS -DLZ_CSV=${CMAKE_CURRENT_BINARY_DIR}/carry_lz.csv)
  # the long flat walk (10 m in 0.25 m steps, 44 s of simulated time)
  corniche_add_until_done(flat_long SCENE assets/scenes/flat_long.yaml DOMAIN 79)
  # ... and with the defaults before the paper's posture weight (assets/controller/posture_0_2.yaml:
  # posture 0.2 on every joint, the preview's L tracked), which a controller file still selects
  corniche_add_until_done(flat_long_posture_0_2 SCENE assets/scenes/flat_long.yaml DOMAIN 83
    ARGS -DCONTROLLER=assets/controller/posture_0_2.yaml)

  # --controller FILE / --print-controller-config errors, round trip and journal replay
  add_test(NAME server_core_controller_file
    COMMAND ${CMAKE_COMMAND} -DSERVER=$<TARGET_FILE:corniche-server> -DDOMAIN=81
            -DWORKDIR=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/controller_file
            -P ${CMAKE_CURRENT_SOURCE_DIR}/controller_file.cmake)
  set_tests_properties(server_core_controller_file PROPERTIES
    LABELS server TIMEOUT 120
    ENVIRONMENT "CYCLONEDDS_URI=<General><Interfaces><NetworkInterface name=\"lo\" multicast=\"true\"/></Interfaces></General>")
endif()

# The same on JVRC-1 (../shared/robots/jvrc1; not registered when it is absent): the scene
# variants of tests/closed_loop/data name tests/control/model/data/jvrc1.yaml as their robot.
if(TARGET corniche-server AND EXISTS "${PROJECT_SOURCE_DIR}/../shared/robots/jvrc1/urdf/jvrc1.urdf")
  corniche_add_until_done(jvrc1_flat SCENE tests/closed_loop/data/jvrc1_flat.yaml DOMAIN 66)
  # ... at the paper's task weights instead of JVRC-1's pins, with the bounded replan start
  # (data/jvrc1_paper_weights.yaml says why)
  corniche_add_until_done(jvrc1_flat_paper_weights SCENE tests/closed_loop/data/jvrc1_flat.yaml
    DOMAIN 84 ARGS -DCONTROLLER=tests/server/core/data/jvrc1_paper_weights.yaml)
  # The corniche on JVRC-1 (ClosedLoopJvrc1.Corniche, jvrc1_test.cpp has its history), at the
  # defaults + jvrc1.yaml's controller section, and with the 1 kHz eq. (18) file
  corniche_add_until_done(jvrc1_corniche SCENE tests/closed_loop/data/jvrc1_corniche.yaml
    DOMAIN 67 TIMEOUT 600)
  corniche_add_until_done(jvrc1_corniche_eq18 SCENE tests/closed_loop/data/jvrc1_corniche.yaml
    DOMAIN 69 TIMEOUT 600 ARGS -DCONTROLLER=assets/controller/eq18_1khz.yaml)
  # The carry on JVRC-1 (ClosedLoopJvrc1Carry.Carry, jvrc1_carry_test.cpp has its history), with
  # the scene's controller file (bounded replan start, 1 s reference window), and at eq. (18) 1 kHz
  corniche_add_until_done(jvrc1_carry SCENE tests/closed_loop/data/jvrc1_carry.yaml
    DOMAIN 68 TIMEOUT 600 ARGS -DCONTROLLER=tests/closed_loop/data/jvrc1_carry_controller.yaml)
  corniche_add_until_done(jvrc1_carry_eq18 SCENE tests/closed_loop/data/jvrc1_carry.yaml
    DOMAIN 85 TIMEOUT 600 ARGS -DCONTROLLER=tests/closed_loop/data/jvrc1_carry_eq18.yaml)
endif()
