if(CORNICHE_BUILD_SERVER)
  corniche_add_subdirs(sim dds render http core)
endif()
