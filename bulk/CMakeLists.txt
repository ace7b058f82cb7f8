# The bulk DEM engine (split-bottom ring shear) will live here; it takes its
# forces from contact/ through NormalModel::update (the explicit-stepper interface).
add_library(mesocontact_bulk INTERFACE)
add_library(mesocontact::bulk ALIAS mesocontact_bulk)
target_link_libraries(mesocontact_bulk INTERFACE mesocontact::contact)
