corniche_add_subdirs(qp model stance preview wholebody)
