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
mesocontact_test(test_hertz)
mesocontact_test(test_rolling_torsion)

# pytest: the Python API, calibration, the command line; and the notebooks, executed.
if(TARGET mesocontact_python)
  set(_py_env "PYTHONPATH=${MESOCONTACT_PYTHON_DIR};MPLBACKEND=Agg;PYDEVD_DISABLE_FILE_VALIDATION=1")
  add_test(NAME pytest_api COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
           ${CMAKE_CURRENT_SOURCE_DIR}/python --ignore=${CMAKE_CURRENT_SOURCE_DIR}/python/test_notebooks.py)
  add_test(NAME pytest_notebooks COMMAND ${Python3_EXECUTABLE} -m pytest -q -s -p no:cacheprovider
           ${CMAKE_CURRENT_SOURCE_DIR}/python/test_notebooks.py)
  set_tests_properties(pytest_api pytest_notebooks PROPERTIES ENVIRONMENT "${_py_env}")
  # pair_style mesocontact in LAMMPS on 2 MPI ranks (bindings/lammps): skipped, with the reason,
  # where the style is not built or lmp or mpirun is missing
  add_test(NAME lammps_pair_style COMMAND ${Python3_EXECUTABLE} -m pytest -q -s -p no:cacheprovider
           ${CMAKE_CURRENT_SOURCE_DIR}/lammps)
  set_tests_properties(lammps_pair_style PROPERTIES ENVIRONMENT "${_py_env}"
                       SKIP_REGULAR_EXPRESSION "LAMMPS tests skipped")
endif()

# The bulk benchmark against LAMMPS (tests/bench/bench_bulk_vs_lammps.sh runs both).
add_executable(bench_bulk bench/bench_bulk.cpp)
target_link_libraries(bench_bulk PRIVATE mesocontact::bulk)
add_executable(test_bulk unit/test_bulk.cpp)
target_link_libraries(test_bulk PRIVATE mesocontact::bulk mesocontact::collision mesocontact::analytics)
target_include_directories(test_bulk PRIVATE ${PROJECT_SOURCE_DIR}/bulk/src)  # step_phases.hpp
add_test(NAME test_bulk COMMAND test_bulk --log_level=message)
add_executable(test_pair_lanes unit/test_pair_lanes.cpp)
target_link_libraries(test_pair_lanes PRIVATE mesocontact::bulk)
add_test(NAME test_pair_lanes COMMAND test_pair_lanes --log_level=message)
set(lanes_objects)
foreach(set IN ITEMS avx2 avx512)
  if(TARGET mesocontact_lanes_${set})
    list(APPEND lanes_objects ${set} $<TARGET_OBJECTS:mesocontact_lanes_${set}>)
  endif()
endforeach()
if(lanes_objects)
  add_test(NAME lanes_symbols COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_lanes_symbols.sh ${lanes_objects})
endif()
add_executable(test_bulk_rolling unit/test_bulk_rolling.cpp)
target_link_libraries(test_bulk_rolling PRIVATE mesocontact::bulk)
add_test(NAME test_bulk_rolling COMMAND test_bulk_rolling --log_level=message)
add_executable(test_bulk_walls unit/test_bulk_walls.cpp)
target_link_libraries(test_bulk_walls PRIVATE mesocontact::bulk mesocontact::collision)
add_test(NAME test_bulk_walls COMMAND test_bulk_walls --log_level=message)
add_executable(test_agglomerate unit/test_agglomerate.cpp)
target_link_libraries(test_agglomerate PRIVATE mesocontact::bulk)
add_test(NAME test_agglomerate COMMAND test_agglomerate --log_level=message)
add_executable(test_cg unit/test_cg.cpp)
target_link_libraries(test_cg PRIVATE mesocontact::bulk)
add_test(NAME test_cg COMMAND test_cg --log_level=message)
add_executable(test_readers_fuzz unit/test_readers_fuzz.cpp)
target_link_libraries(test_readers_fuzz PRIVATE mesocontact::bulk)
add_test(NAME test_readers_fuzz COMMAND test_readers_fuzz --log_level=message)
add_executable(bench_cg bench/bench_cg.cpp)
target_link_libraries(bench_cg PRIVATE mesocontact::bulk)

# find_package(mesocontact) works after cmake --install: install into a folder of the build tree,
# then configure, build and run tests/consumer (a user's own project) against it.
# (Not in the sanitizer build: a plain consumer cannot link instrumented libraries.)
set(_prefix ${CMAKE_BINARY_DIR}/consumer-install)
if(NOT MESOCONTACT_SANITIZE)
add_test(NAME consumer_project COMMAND ${CMAKE_COMMAND} -DBUILD=${CMAKE_BINARY_DIR} -DPREFIX=${_prefix}
         -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer -DWORK=${CMAKE_BINARY_DIR}/consumer-build
         -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
endif()
