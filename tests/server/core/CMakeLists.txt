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

# corniche-server runs the flat walk with the whole-body controller to its end, as a user would:
# exit status 0 and the report's acceptance figures (completion, no fall, CoM RMS against the
# preview plan, friction-cone violations). Its own DDS domain on loopback.
if(TARGET corniche-server)
  add_test(NAME server_core_until_done_flat
    COMMAND ${CMAKE_COMMAND} -DSERVER=$<TARGET_FILE:corniche-server>
            -DSCENE=assets/scenes/flat.yaml -DREPORT=${CMAKE_CURRENT_BINARY_DIR}/flat_report.json
            -DLZ_CSV=${CMAKE_CURRENT_BINARY_DIR}/flat_lz.csv -DDOMAIN=76 -DWORKDIR=${PROJECT_SOURCE_DIR}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/until_done_report.cmake)
  set_tests_properties(server_core_until_done_flat PROPERTIES
    LABELS "server;closed_loop" TIMEOUT 300
    ENVIRONMENT "CYCLONEDDS_URI=<General><Interfaces><NetworkInterface name=\"lo\" multicast=\"true\"/></Interfaces></General>")
endif()

# The flat walk with a controller file (assets/controller/eq18_1khz.yaml: eq. (18) with torque
# variables at 1 kHz, not the defaults) and --wbc-period 2 over it: the report records the
# configuration the layers gave (the flag's period, the file's formulation) and the QP ran once
# every 2 steps.
if(TARGET corniche-server)
  add_test(NAME server_core_until_done_flat_controller_file
    COMMAND ${CMAKE_COMMAND} -DSERVER=$<TARGET_FILE:corniche-server>
            -DSCENE=assets/scenes/flat.yaml -DCONTROLLER=assets/controller/eq18_1khz.yaml
            -DEXTRA_ARGS=--wbc-period$<SEMICOLON>2
            -DEXPECT_WBC_PERIOD=2 -DEXPECT_ELIMINATE_TORQUES=false
            -DREPORT=${CMAKE_CURRENT_BINARY_DIR}/flat_controller_file_report.json
            -DDOMAIN=80 -DWORKDIR=${PROJECT_SOURCE_DIR}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/until_done_report.cmake)
  set_tests_properties(server_core_until_done_flat_controller_file PROPERTIES
    LABELS "server;closed_loop" TIMEOUT 300
    ENVIRONMENT "CYCLONEDDS_URI=<General><Interfaces><NetworkInterface name=\"lo\" multicast=\"true\"/></Interfaces></General>")
  # --controller FILE / --print-controller-config errors, round trip and journal replay
  add_test(NAME server_core_controller_file
    COMMAND ${CMAKE_COMMAND} -DSERVER=$<TARGET_FILE:corniche-server> -DDOMAIN=81
            -DWORKDIR=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/controller_file
            -P ${CMAKE_CURRENT_SOURCE_DIR}/controller_file.cmake)
  set_tests_properties(server_core_controller_file PROPERTIES
    LABELS server TIMEOUT 120
    ENVIRONMENT "CYCLONEDDS_URI=<General><Interfaces><NetworkInterface name=\"lo\" multicast=\"true\"/></Interfaces></General>")
endif()

# The flat walk in torque mode (--joint-mode torque: Bullet applies the QP's torques, no joint
# PD; the QP runs every step on the measured state, whatever the configuration says).
if(TARGET corniche-server)
  add_test(NAME server_core_until_done_flat_torque
    COMMAND ${CMAKE_COMMAND} -DSERVER=$<TARGET_FILE:corniche-server>
            -DSCENE=assets/scenes/flat.yaml -DEXTRA_ARGS=--joint-mode$<SEMICOLON>torque
            -DEXPECT_WBC_PERIOD=1 -DEXPECT_JOINT_MODE=torque
            -DREPORT=${CMAKE_CURRENT_BINARY_DIR}/flat_torque_report.json
            -DDOMAIN=82 -DWORKDIR=${PROJECT_SOURCE_DIR}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/until_done_report.cmake)
  set_tests_properties(server_core_until_done_flat_torque PROPERTIES
    LABELS "server;closed_loop" TIMEOUT 300
    ENVIRONMENT "CYCLONEDDS_URI=<General><Interfaces><NetworkInterface name=\"lo\" multicast=\"true\"/></Interfaces></General>")
endif()

# The same on the paper's corniche (Fig. 3): left hand on the plank while the feet cross the
# 0.15 m ridge, then off the other end.
if(TARGET corniche-server)
  add_test(NAME server_core_until_done_corniche
    COMMAND ${CMAKE_COMMAND} -DSERVER=$<TARGET_FILE:corniche-server>
            -DSCENE=assets/scenes/corniche.yaml
            -DREPORT=${CMAKE_CURRENT_BINARY_DIR}/corniche_report.json
            -DDOMAIN=77 -DWORKDIR=${PROJECT_SOURCE_DIR}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/until_done_report.cmake)
  set_tests_properties(server_core_until_done_corniche PROPERTIES
    LABELS "server;closed_loop" TIMEOUT 600
    ENVIRONMENT "CYCLONEDDS_URI=<General><Interfaces><NetworkInterface name=\"lo\" multicast=\"true\"/></Interfaces></General>")
endif()

# The same on the paper's carry (Fig. 4): the 2 kg box taken from its pedestal with both hands,
# lifted, then carried over a stair step, a slope and a landing.
if(TARGET corniche-server)
  add_test(NAME server_core_until_done_carry
    COMMAND ${CMAKE_COMMAND} -DSERVER=$<TARGET_FILE:corniche-server>
            -DSCENE=assets/scenes/carry.yaml
            -DREPORT=${CMAKE_CURRENT_BINARY_DIR}/carry_report.json
            -DLZ_CSV=${CMAKE_CURRENT_BINARY_DIR}/carry_lz.csv -DDOMAIN=78
            -DWORKDIR=${PROJECT_SOURCE_DIR}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/until_done_report.cmake)
  # the run also writes the Fig. 5 CSV (L̇z whole-body vs preview) to carry_lz.csv
  set_tests_properties(server_core_until_done_carry PROPERTIES
    LABELS "server;closed_loop" TIMEOUT 600
    ENVIRONMENT "CYCLONEDDS_URI=<General><Interfaces><NetworkInterface name=\"lo\" multicast=\"true\"/></Interfaces></General>")
endif()

# The same on the long flat walk (10 m in 0.25 m steps, 44 s of simulated time; ~30 s wall on
# the loaded 2-core machine).
if(TARGET corniche-server)
  add_test(NAME server_core_until_done_flat_long
    COMMAND ${CMAKE_COMMAND} -DSERVER=$<TARGET_FILE:corniche-server>
            -DSCENE=assets/scenes/flat_long.yaml
            -DREPORT=${CMAKE_CURRENT_BINARY_DIR}/flat_long_report.json
            -DDOMAIN=79 -DWORKDIR=${PROJECT_SOURCE_DIR}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/until_done_report.cmake)
  set_tests_properties(server_core_until_done_flat_long PROPERTIES
    LABELS "server;closed_loop" TIMEOUT 300
    ENVIRONMENT "CYCLONEDDS_URI=<General><Interfaces><NetworkInterface name=\"lo\" multicast=\"true\"/></Interfaces></General>")
endif()

# The same on JVRC-1 (../shared/robots/jvrc1; not registered when it is absent): the scene
# variants of tests/closed_loop/data name tests/control/model/data/jvrc1.yaml as their robot.
if(TARGET corniche-server AND EXISTS "${PROJECT_SOURCE_DIR}/../shared/robots/jvrc1/urdf/jvrc1.urdf")
  add_test(NAME server_core_until_done_jvrc1_flat
    COMMAND ${CMAKE_COMMAND} -DSERVER=$<TARGET_FILE:corniche-server>
            -DSCENE=tests/closed_loop/data/jvrc1_flat.yaml
            -DREPORT=${CMAKE_CURRENT_BINARY_DIR}/jvrc1_flat_report.json
            -DDOMAIN=66 -DWORKDIR=${PROJECT_SOURCE_DIR}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/until_done_report.cmake)
  # 11.5 s simulated, ~2 s wall (needs server/sim/shapes.cpp's exact mesh hulls, b669419)
  set_tests_properties(server_core_until_done_jvrc1_flat PROPERTIES
    LABELS "server;closed_loop" TIMEOUT 300
    ENVIRONMENT "CYCLONEDDS_URI=<General><Interfaces><NetworkInterface name=\"lo\" multicast=\"true\"/></Interfaces></General>")
  add_test(NAME server_core_until_done_jvrc1_corniche
    COMMAND ${CMAKE_COMMAND} -DSERVER=$<TARGET_FILE:corniche-server>
            -DSCENE=tests/closed_loop/data/jvrc1_corniche.yaml
            -DREPORT=${CMAKE_CURRENT_BINARY_DIR}/jvrc1_corniche_report.json
            -DDOMAIN=67 -DWORKDIR=${PROJECT_SOURCE_DIR}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/until_done_report.cmake)
  # Disabled with ClosedLoopJvrc1.DISABLED_Corniche (tests/closed_loop/jvrc1_test.cpp says why):
  # JVRC-1 falls in the first palm placement / the ridge shuffle.
  set_tests_properties(server_core_until_done_jvrc1_corniche PROPERTIES
    LABELS "server;closed_loop" TIMEOUT 600 DISABLED TRUE
    ENVIRONMENT "CYCLONEDDS_URI=<General><Interfaces><NetworkInterface name=\"lo\" multicast=\"true\"/></Interfaces></General>")
  add_test(NAME server_core_until_done_jvrc1_carry
    COMMAND ${CMAKE_COMMAND} -DSERVER=$<TARGET_FILE:corniche-server>
            -DSCENE=tests/closed_loop/data/jvrc1_carry.yaml
            -DREPORT=${CMAKE_CURRENT_BINARY_DIR}/jvrc1_carry_report.json
            -DDOMAIN=68 -DWORKDIR=${PROJECT_SOURCE_DIR}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/until_done_report.cmake)
  # Disabled with ClosedLoopJvrc1Carry.DISABLED_Carry (tests/closed_loop/jvrc1_carry_test.cpp says
  # why): JVRC-1 falls at 6.8 s in the first carried side step.
  set_tests_properties(server_core_until_done_jvrc1_carry PROPERTIES
    LABELS "server;closed_loop" TIMEOUT 600 DISABLED TRUE
    ENVIRONMENT "CYCLONEDDS_URI=<General><Interfaces><NetworkInterface name=\"lo\" multicast=\"true\"/></Interfaces></General>")
endif()
