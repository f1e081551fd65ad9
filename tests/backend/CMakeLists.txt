# Back-end tests and benchmarks.
