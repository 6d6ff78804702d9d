corniche_add_test(NAME render_test
  SOURCES renderer_test.cpp camera_test.cpp mesh_loader_test.cpp jpeg_test.cpp
  LIBS corniche_render
  LABELS render)

corniche_add_test(NAME render_scene_test
  SOURCES scene_drawer_test.cpp
  LIBS corniche_render_scene corniche_model
  LABELS render)
