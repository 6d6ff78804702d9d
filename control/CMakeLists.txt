# The controllers: pure C++ and Eigen. Never Bullet, DDS, GL or HTTP here.
corniche_add_subdirs(qp model scene stance preview wholebody)
