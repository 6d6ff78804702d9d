corniche_add_subdirs(qp model preview wholebody)
