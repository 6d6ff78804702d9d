# Benchmarks (Google Benchmark, Release). Run by hand; figures go in bench/README.md.
corniche_add_subdirs(control server closed_loop)
