corniche_add_subdirs(sim dds render http core)
