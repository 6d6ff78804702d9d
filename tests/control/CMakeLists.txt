corniche_add_subdirs(qp model scene stance preview wholebody)
