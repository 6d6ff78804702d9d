# Closed-loop acceptance in the Bullet simulation (the controllers never include Bullet: these
# tests link corniche_sim next to corniche_wholebody).
if(TARGET corniche_sim AND TARGET corniche_wholebody)
  corniche_add_test(NAME closed_loop_test SOURCES standing_test.cpp
    LIBS corniche_wholebody corniche_sim LABELS closed_loop TIMEOUT 900)
  corniche_add_test(NAME closed_loop_carry_test SOURCES carry_test.cpp
    LIBS corniche_wholebody corniche_sim LABELS closed_loop TIMEOUT 900)
  corniche_add_test(NAME closed_loop_corniche_test SOURCES corniche_test.cpp
    LIBS corniche_wholebody corniche_sim LABELS closed_loop TIMEOUT 900)
endif()
if(TARGET corniche_sim AND TARGET corniche_wholebody)
  corniche_add_test(NAME closed_loop_flat_long_test SOURCES flat_long_test.cpp
    LIBS corniche_wholebody corniche_sim LABELS closed_loop TIMEOUT 900)
endif()
# JVRC-1 (skipped when ../shared/robots/jvrc1 is absent): flat, corniche, carry fitted to its size
if(TARGET corniche_sim AND TARGET corniche_wholebody)
  corniche_add_test(NAME closed_loop_jvrc1_test SOURCES jvrc1_test.cpp
    LIBS corniche_wholebody corniche_sim LABELS closed_loop TIMEOUT 900)
endif()
if(TARGET corniche_sim AND TARGET corniche_wholebody)
  corniche_add_test(NAME closed_loop_jvrc1_carry_test SOURCES jvrc1_carry_test.cpp
    LIBS corniche_wholebody corniche_sim LABELS closed_loop TIMEOUT 900)
endif()
if(TARGET corniche_sim AND TARGET corniche_wholebody)
  corniche_add_test(NAME closed_loop_torque_mode_test SOURCES torque_mode_test.cpp
    LIBS corniche_wholebody corniche_sim LABELS closed_loop TIMEOUT 900)
endif()
