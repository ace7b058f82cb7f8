# Boost.Test suites, run by ctest. Each is a separate executable so ctest -j2 uses both cores.
find_package(Boost REQUIRED)  # libboost-test-dev (header-only runner)
function(mesocontact_test name)
  add_executable(${name} unit/${name}.cpp)
  target_link_libraries(${name} PRIVATE mesocontact::collision mesocontact::analytics)
  add_test(NAME ${name} COMMAND ${name} --log_level=message)
endfunction()
mesocontact_test(test_collision_vs_closed_forms)

# Benchmarks: built, never run as tests.
add_executable(bench_collision bench/bench_collision.cpp)
target_link_libraries(bench_collision PRIVATE mesocontact::collision mesocontact::analytics)
mesocontact_test(test_contact_laws)
mesocontact_test(test_collisions)
mesocontact_test(test_analytics)
mesocontact_test(test_robustness)
