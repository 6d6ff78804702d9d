# Closed-loop acceptance in the Bullet simulation (the controllers never include Bullet: these
# tests link corniche_sim next to corniche_wholebody). The JVRC-1 tests skip when
# ../shared/robots/jvrc1 is absent (flat, corniche, carry fitted to its size).
if(TARGET corniche_sim AND TARGET corniche_wholebody)
  foreach(t IN ITEMS standing carry corniche flat_long jvrc1 jvrc1_carry torque_mode)
    if(t STREQUAL "standing")
      set(name closed_loop_test)
    else()
      set(name closed_loop_${t}_test)
    endif()
    corniche_add_test(NAME ${name} SOURCES ${t}_test.cpp
      LIBS corniche_wholebody corniche_sim LABELS closed_loop TIMEOUT 900)
  endforeach()
endif()
