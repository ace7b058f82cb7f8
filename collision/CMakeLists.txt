# Binary collisions: CVODE, the exact event-driven method (GSL root bracketing), velocity Verlet.
add_library(mesocontact_collision src/collision.cpp src/cvode.cpp src/exact.cpp)
add_library(mesocontact::collision ALIAS mesocontact_collision)
target_include_directories(mesocontact_collision PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(mesocontact_collision PUBLIC mesocontact::contact Threads::Threads
                      PRIVATE mesocontact_sundials GSL::gsl)
set_target_properties(mesocontact_collision PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME collision)

# The main job: the restitution table of the thesis's fig. 3.7.
add_executable(mesocontact-restitution restitution_table.cpp)
target_link_libraries(mesocontact-restitution PRIVATE mesocontact::collision mesocontact::analytics)
set_target_properties(mesocontact-restitution PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(DIRECTORY include/ DESTINATION include)
install(TARGETS mesocontact_collision EXPORT mesocontact-targets)
install(TARGETS mesocontact-restitution)
