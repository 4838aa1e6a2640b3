# Benchmarks are programs, not tests: they print figures for the issue notes (see bench/README.md).
add_executable(gso_bench_physics bench_physics.cpp)
target_link_libraries(gso_bench_physics PRIVATE gso_physics)
add_executable(gso_bench_render bench_render.cpp)
target_link_libraries(gso_bench_render PRIVATE gso_render gso_physics)
