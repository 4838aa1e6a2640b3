# Benchmarks are programs, not tests: they print figures for the issue notes (see bench/README.md).
add_executable(gso_bench_physics bench_physics.cpp)
target_link_libraries(gso_bench_physics PRIVATE gso_physics)
add_executable(gso_bench_render bench_render.cpp)
target_link_libraries(gso_bench_render PRIVATE gso_render gso_physics)
# The ODE check (bench/ode-check, docs/model.md §3): the April-2007 Sphere in gso, and in ODE 0.16 when Debian's
# libode-dev is installed (bench/ode-check installs it).
add_executable(gso_bench_contact_bounce contact_bounce.cpp)
target_link_libraries(gso_bench_contact_bounce PRIVATE gso_physics gso_scene)
add_executable(gso_bench_ode_check ode_check/gso_2007.cpp)
target_link_libraries(gso_bench_ode_check PRIVATE gso_physics gso_scene)
pkg_check_modules(ODE QUIET IMPORTED_TARGET ode)
if(ODE_FOUND)
  add_executable(gso_ode_2007 ode_check/ode_2007.cpp)
  target_link_libraries(gso_ode_2007 PRIVATE PkgConfig::ODE)
  # The paper's closed loop on ODE's Sphere with gso's controller, noise and reward (bench/ode-closed-loop).
  add_executable(gso_ode_closed_loop ode_check/ode_closed_loop.cpp)
  target_link_libraries(gso_ode_closed_loop PRIVATE PkgConfig::ODE gso_run gso_physics gso_scene gso_control gso_store fmt::fmt)
endif()
