corniche_add_test(NAME scene_parse_test SOURCES parse_test.cpp LIBS corniche_scene LABELS unit)
corniche_add_test(NAME scene_walk_test SOURCES walk_test.cpp LIBS corniche_scene LABELS unit)
corniche_add_test(NAME scene_files_test SOURCES files_test.cpp LIBS corniche_scene corniche_model
  LABELS unit)
corniche_add_test(NAME scene_polygon_test SOURCES polygon_test.cpp LIBS corniche_scene LABELS unit)
