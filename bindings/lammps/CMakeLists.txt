# The LAMMPS pair style `mesocontact` (README.md here): a shared library that Debian's `lmp`
# loads at run time, compiled against LAMMPS's own sources (Debian's liblammps-dev lacks the
# headers a pair style needs: fix_neigh_history.h, lammpsplugin.h, fmt/). Built where those
# sources, MPI and the LAMMPS library are found; skipped with a message otherwise (the rest of
# the project does not need it).
set(MESOCONTACT_LAMMPS_SOURCE "" CACHE PATH
  "LAMMPS's src/ folder, of the version of the lmp that will load the style (bindings/lammps/get-lammps-source.sh)")
set(_lmp_src "${MESOCONTACT_LAMMPS_SOURCE}")
if(NOT _lmp_src)
  # where get-lammps-source.sh puts it by default
  if(DEFINED ENV{XDG_CACHE_HOME})
    set(_cache "$ENV{XDG_CACHE_HOME}")
  else()
    set(_cache "$ENV{HOME}/.cache")
  endif()
  file(GLOB _found LIST_DIRECTORIES true "${_cache}/mesocontact/lammps-source/lammps-*/src")
  if(_found)
    list(GET _found 0 _lmp_src)
  endif()
endif()
find_library(MESOCONTACT_LAMMPS_LIBRARY NAMES lammps liblammps.so.0 PATHS /usr/lib/x86_64-linux-gnu)
find_package(MPI COMPONENTS CXX QUIET)
find_program(MESOCONTACT_LMP lmp)
find_program(MESOCONTACT_MPIRUN NAMES mpirun mpiexec)

set(_why "")
if(MESOCONTACT_SANITIZE)
  set(_why "a sanitizer build (an ASan-instrumented library cannot load into Debian's lmp)")
elseif(NOT _lmp_src OR NOT EXISTS "${_lmp_src}/fix_neigh_history.h" OR NOT EXISTS "${_lmp_src}/fmt/format.h")
  set(_why "LAMMPS's sources not found (bindings/lammps/get-lammps-source.sh fetches Debian's, or -DMESOCONTACT_LAMMPS_SOURCE=<lammps>/src)")
elseif(NOT MESOCONTACT_LAMMPS_LIBRARY)
  set(_why "the LAMMPS library not found (Debian: apt-get install lammps)")
elseif(NOT MPI_CXX_FOUND)
  set(_why "MPI not found (Debian: apt-get install libopenmpi-dev)")
endif()
if(_why)
  message(STATUS "mesocontact: the LAMMPS pair style is not built: ${_why}")
  set(MESOCONTACT_LAMMPS_BUILT OFF CACHE INTERNAL "")
  return()
endif()
message(STATUS "mesocontact: the LAMMPS pair style is built against ${_lmp_src}")
set(MESOCONTACT_LAMMPS_BUILT ON CACHE INTERNAL "")

add_library(mesocontact_lammps SHARED pair_mesocontact.cpp fix_wall_mesocontact.cpp register.cpp)
target_include_directories(mesocontact_lammps SYSTEM PRIVATE "${_lmp_src}")
# the bulk engine's walls (header-only geometry: bulk/src/walls.hpp) for fix wall/mesocontact
target_include_directories(mesocontact_lammps PRIVATE ${PROJECT_SOURCE_DIR}/bulk/src ${PROJECT_SOURCE_DIR}/bulk/include)
target_compile_definitions(mesocontact_lammps PRIVATE LAMMPS_SMALLBIG OMPI_SKIP_MPICXX)
# and the bulk engine's vector pair pass (bulk/src/pair_block.hpp: its kernels and their dispatch)
target_link_libraries(mesocontact_lammps PRIVATE mesocontact::contact mesocontact::bulk MPI::MPI_CXX "${MESOCONTACT_LAMMPS_LIBRARY}")
# Only the registration functions are exported (register.cpp): the kernels' inline functions
# stay inside the library, inlined and never called through the PLT
set_target_properties(mesocontact_lammps PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
# LAMMPS's headers are not written for -Wshadow -Wpedantic; the project's own code keeps them
target_compile_options(mesocontact_lammps PRIVATE -Wno-shadow -Wno-unused-parameter)
set_target_properties(mesocontact_lammps PROPERTIES OUTPUT_NAME mesocontact_lammps
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lammps)
set(MESOCONTACT_LAMMPS_DIR ${PROJECT_BINARY_DIR}/lammps CACHE INTERNAL "")
set(MESOCONTACT_LAMMPS_PLUGIN $<TARGET_FILE:mesocontact_lammps>)
# build/lammps/load.py and mesocontact.lmp: `include build/lammps/mesocontact.lmp` in an input deck
configure_file(load.py.in ${PROJECT_BINARY_DIR}/lammps/load.py.in @ONLY)
file(GENERATE OUTPUT ${PROJECT_BINARY_DIR}/lammps/load.py INPUT ${PROJECT_BINARY_DIR}/lammps/load.py.in)
configure_file(mesocontact.lmp.in ${PROJECT_BINARY_DIR}/lammps/mesocontact.lmp @ONLY)
