# The bulk DEM engine (split-bottom ring shear). Forces come from contact/ through
# NormalModel::update and CoulombFriction::update; OpenMP over pairs and particles.
find_package(OpenMP REQUIRED COMPONENTS CXX)  # GCC's libgomp
add_library(mesocontact_bulk src/simulation.cpp src/checkpoint.cpp src/ring_shear.cpp src/run_folder.cpp src/coarse_graining.cpp src/cg_volume.cpp src/agglomerate.cpp)
add_library(mesocontact::bulk ALIAS mesocontact_bulk)
target_include_directories(mesocontact_bulk PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)  # libeigen3-dev: tensors and eigen-decompositions of the coarse-grained fields
target_link_libraries(mesocontact_bulk PUBLIC mesocontact::contact PRIVATE OpenMP::OpenMP_CXX Eigen3::Eigen)
set_target_properties(mesocontact_bulk PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME bulk)
# sqrt without the errno branch (results unchanged: no input here is negative or NaN by design).
target_compile_options(mesocontact_bulk PRIVATE -fno-math-errno)

# The vector pair pass (src/pair_block.hpp): src/pair_lanes.cpp compiled once per x86-64
# instruction set, each in its own namespace (no inline function compiled for one set can then
# stand in for another's at link time); src/pair_lanes_dispatch.cpp picks one at run time from
# what the CPU has. Elsewhere (or with a compiler without the flags) only the scalar kernel is built.
target_sources(mesocontact_bulk PRIVATE src/pair_lanes_dispatch.cpp)
include(CheckCXXCompilerFlag)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  foreach(set IN ITEMS avx2 avx512)
    if(set STREQUAL "avx2")
      set(flag -mavx2)
      set(width 4)
    else()
      set(flag -mavx512f)
      set(width 8)
    endif()
    check_cxx_compiler_flag(${flag} MESOCONTACT_COMPILER_HAS_${set})
    if(MESOCONTACT_COMPILER_HAS_${set})
      add_library(mesocontact_lanes_${set} OBJECT src/pair_lanes.cpp)
      target_link_libraries(mesocontact_lanes_${set} PRIVATE mesocontact::contact)
      target_compile_options(mesocontact_lanes_${set} PRIVATE ${flag} -fno-math-errno)
      target_compile_definitions(mesocontact_lanes_${set} PRIVATE MESOCONTACT_LANES_NS=${set} MESOCONTACT_LANES_WIDTH=${width}
                                 MESOCONTACT_LANES_NAME="${set}")
      set_target_properties(mesocontact_lanes_${set} PROPERTIES POSITION_INDEPENDENT_CODE ON)
      target_sources(mesocontact_bulk PRIVATE $<TARGET_OBJECTS:mesocontact_lanes_${set}>)
      string(TOUPPER ${set} SET)
      target_compile_definitions(mesocontact_bulk PRIVATE MESOCONTACT_HAVE_${SET})
    endif()
  endforeach()
endif()

# The ring-shear command line from C++ (the Python one is `mesocontact ringshear`).
add_executable(mesocontact-ringshear ringshear_main.cpp)
target_link_libraries(mesocontact-ringshear PRIVATE mesocontact::bulk)
set_target_properties(mesocontact-ringshear PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(DIRECTORY include/ DESTINATION include)
install(TARGETS mesocontact_bulk EXPORT mesocontact-targets)
install(TARGETS mesocontact-ringshear)

# The agglomerate test of appendix 3.D from C++ (the Python one, which also draws the loops, is
# `mesocontact agglomerate`).
add_executable(mesocontact-agglomerate agglomerate_main.cpp)
target_link_libraries(mesocontact-agglomerate PRIVATE mesocontact::bulk)
set_target_properties(mesocontact-agglomerate PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS mesocontact-agglomerate)
