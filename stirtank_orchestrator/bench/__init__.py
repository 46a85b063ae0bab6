"""Benchmarks (``make bench``): coupling overhead, throughput, parallel efficiency, costs."""
