corniche_add_test(NAME preview_controller_test SOURCES controller_test.cpp LIBS corniche_preview
                  LABELS unit TIMEOUT 120)
