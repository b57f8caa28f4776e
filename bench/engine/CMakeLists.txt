pipe_add_benchmark(bench_engine SOURCES engine_bench.cpp LIBRARIES pipe::engine)
