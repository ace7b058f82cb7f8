# The pybind11 module `mesocontact` will be built here (pybind11-dev, python3-numpy).
