corniche_add_test(NAME render_test
  SOURCES renderer_test.cpp camera_test.cpp mesh_loader_test.cpp jpeg_test.cpp
  LIBS corniche_render
  LABELS render)
