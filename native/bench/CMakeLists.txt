# Plain C++ loops over the math core, for scripts/bench_math.py (binding overhead).
add_executable(rotkit_bench bench_math.cpp)
target_link_libraries(rotkit_bench PRIVATE rotkit_core)
