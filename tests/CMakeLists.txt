# Tests mirror the source folders.
corniche_add_subdirs(support control server client web closed_loop)
