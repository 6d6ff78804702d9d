corniche_add_test(NAME stance_timing_swing_test SOURCES timing_swing_test.cpp LIBS corniche_stance
                  LABELS unit TIMEOUT 60)
corniche_add_test(NAME stance_sequence_test SOURCES sequence_test.cpp
                  LIBS corniche_stance corniche_preview LABELS unit TIMEOUT 60)
corniche_add_test(NAME stance_approach_test SOURCES approach_test.cpp LIBS corniche_stance
                  LABELS unit TIMEOUT 60)
