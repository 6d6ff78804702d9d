corniche_add_test(NAME preview_controller_test SOURCES controller_test.cpp LIBS corniche_preview
                  LABELS unit TIMEOUT 120)
corniche_add_test(NAME preview_reference_test SOURCES reference_test.cpp LIBS corniche_preview
                  LABELS unit TIMEOUT 60)
corniche_add_test(NAME preview_flywheel_test SOURCES flywheel_test.cpp LIBS corniche_preview
                  LABELS unit TIMEOUT 60)
if(TARGET corniche_qp_reference)
  corniche_add_test(NAME preview_ipopt_test SOURCES ipopt_test.cpp
                    LIBS corniche_preview corniche_qp_reference LABELS unit TIMEOUT 120)
  corniche_add_test(NAME preview_structured_test SOURCES structured_test.cpp
                    LIBS corniche_preview corniche_qp_reference LABELS unit TIMEOUT 120)
endif()
corniche_add_test(NAME preview_no_allocation_test SOURCES no_allocation_test.cpp
                  LIBS corniche_preview corniche_test_allocation LABELS unit TIMEOUT 60)
find_package(nlohmann_json 3 REQUIRED)
corniche_add_test(NAME preview_tool_test SOURCES tool_test.cpp LIBS nlohmann_json::nlohmann_json
                  LABELS unit TIMEOUT 120)
target_compile_definitions(preview_tool_test PRIVATE
  CORNICHE_PREVIEW_TOOL="$<TARGET_FILE:corniche-preview>")
add_dependencies(preview_tool_test corniche-preview)
corniche_add_test(NAME preview_axis_goal_test SOURCES axis_goal_test.cpp LIBS corniche_preview
                  LABELS unit TIMEOUT 60)
corniche_add_test(NAME preview_replan_start_test SOURCES replan_start_test.cpp
                  LIBS corniche_preview LABELS unit TIMEOUT 60)
# The policy in the loop: Mistral in Bullet, one displaced measurement at a replan.
if(TARGET corniche_sim AND TARGET corniche_wholebody)
  corniche_add_test(NAME preview_replan_policy_test SOURCES replan_policy_test.cpp
                    LIBS corniche_wholebody corniche_sim LABELS closed_loop TIMEOUT 300)
endif()
