# The Python package `mesocontact`: the compiled core (pybind11) plus the pure-Python
# layer in python/mesocontact (calibration, re-tuning, figures, command line).
# Built against Debian's /usr/bin/python3 unless -DPython3_EXECUTABLE says otherwise.
option(MESOCONTACT_PYTHON "Build the Python package (pybind11-dev, python3-numpy)" ON)
if(NOT MESOCONTACT_PYTHON)
  return()
endif()

if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter the module is built for")
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG REQUIRED)  # pybind11-dev

set(MESOCONTACT_PYTHON_DIR ${PROJECT_BINARY_DIR}/python CACHE INTERNAL "")
pybind11_add_module(mesocontact_python src/module.cpp src/bulk.cpp src/cg.cpp src/agglomerate.cpp)
target_link_libraries(mesocontact_python PRIVATE mesocontact::collision mesocontact::analytics mesocontact::bulk)
set_target_properties(mesocontact_python PROPERTIES OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${MESOCONTACT_PYTHON_DIR}/mesocontact)

# The pure-Python files go beside the module, so that build/python is importable.
file(GLOB_RECURSE MESOCONTACT_PY_SOURCES CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/python python/*.py)
foreach(f ${MESOCONTACT_PY_SOURCES})
  configure_file(python/${f} ${MESOCONTACT_PYTHON_DIR}/${f} COPYONLY)
endforeach()

# build/mesocontact: the command line (python3 -m mesocontact) run from the build tree.
configure_file(mesocontact.in ${PROJECT_BINARY_DIR}/mesocontact @ONLY
  FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)

# cmake --install: into <prefix>/lib/python3.X/dist-packages (Debian; site-packages elsewhere), a path
# relative to the install prefix so that `cmake --install build --prefix DIR` works; the default prefix
# /usr/local is on the path of Debian's /usr/bin/python3. MESOCONTACT_PYTHON_INSTALL_DIR overrides it.
if(NOT MESOCONTACT_PYTHON_INSTALL_DIR)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c
    "import sys, sysconfig; d = 'dist-packages' if 'dist-packages' in sysconfig.get_path('purelib') else 'site-packages'; print(f'lib/python{sys.version_info[0]}.{sys.version_info[1]}/{d}')"
    OUTPUT_VARIABLE MESOCONTACT_PYTHON_INSTALL_DIR OUTPUT_STRIP_TRAILING_WHITESPACE)
endif()
install(TARGETS mesocontact_python LIBRARY DESTINATION ${MESOCONTACT_PYTHON_INSTALL_DIR}/mesocontact)
install(DIRECTORY python/mesocontact DESTINATION ${MESOCONTACT_PYTHON_INSTALL_DIR} FILES_MATCHING PATTERN "*.py")
