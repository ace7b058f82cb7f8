# The contact laws: header-only, no dependencies.
add_library(mesocontact_contact INTERFACE)
add_library(mesocontact::contact ALIAS mesocontact_contact)
# mesocontact/version.hpp: the project's version, generated once into the build tree
configure_file(version.hpp.in ${PROJECT_BINARY_DIR}/include/mesocontact/version.hpp @ONLY)
target_include_directories(mesocontact_contact INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(mesocontact_contact INTERFACE cxx_std_20)
set_target_properties(mesocontact_contact PROPERTIES EXPORT_NAME contact)
install(TARGETS mesocontact_contact EXPORT mesocontact-targets)
install(DIRECTORY include/ DESTINATION include)
install(FILES ${PROJECT_BINARY_DIR}/include/mesocontact/version.hpp DESTINATION include/mesocontact)
