corniche_add_test(NAME sim_standing_test SOURCES standing_test.cpp LIBS corniche_sim LABELS unit)
corniche_add_test(NAME sim_kinematics_test SOURCES kinematics_test.cpp LIBS corniche_sim LABELS unit)
corniche_add_test(NAME sim_scenes_test SOURCES scenes_test.cpp LIBS corniche_sim LABELS unit)
corniche_add_test(NAME sim_dynamics_test SOURCES dynamics_test.cpp LIBS corniche_sim LABELS unit)
corniche_add_test(NAME sim_objects_test SOURCES objects_test.cpp LIBS corniche_sim LABELS unit)
corniche_add_test(NAME sim_determinism_test SOURCES determinism_test.cpp LIBS corniche_sim
  LABELS unit)
corniche_add_test(NAME sim_jvrc_test SOURCES jvrc_test.cpp LIBS corniche_sim LABELS unit)
corniche_add_test(NAME sim_actuation_test SOURCES actuation_test.cpp
                  LIBS corniche_sim corniche_test_allocation LABELS unit)
corniche_add_test(NAME sim_contact_solver_test SOURCES contact_solver_test.cpp LIBS corniche_sim
  LABELS unit)
corniche_add_test(NAME sim_object_wrench_test SOURCES object_wrench_test.cpp LIBS corniche_sim
  LABELS unit)
corniche_add_test(NAME sim_joint_space_inertia_test SOURCES joint_space_inertia_test.cpp
  LIBS corniche_sim LABELS unit)
corniche_add_test(NAME sim_link_touch_test SOURCES link_touch_test.cpp LIBS corniche_sim LABELS unit)
corniche_add_test(NAME sim_link_space_test SOURCES link_space_test.cpp LIBS corniche_sim LABELS unit)
