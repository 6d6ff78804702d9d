# Tests mirror the source folders.
corniche_add_subdirs(control server client web closed_loop)
