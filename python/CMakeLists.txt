# The Python module `rigmap` (pybind11): a front-end like the command line, over the same
# libraries. Built into build/python/ (PYTHONPATH=build/python python3 -c "import
# rigmap"); `make install-python` installs it into the interpreter's site-packages.
file(GLOB PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# NO_EXTRAS: no link-time optimisation (it made linking the module minutes long on 2 cores).
pybind11_add_module(rigmap_python NO_EXTRAS ${PYTHON_SOURCES})
set_target_properties(rigmap_python PROPERTIES OUTPUT_NAME rigmap)
target_link_libraries(rigmap_python PRIVATE rigmap_cli)
rigmap_warnings(rigmap_python)
# The interpreter's own site-packages for local installs (sysconfig's platlib: on Debian
# /usr/local/lib/python3.11/dist-packages, not the distribution's /usr/lib/python3/dist-packages).
if(NOT DEFINED RIGMAP_PYTHON_INSTALL_DIR)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
                  OUTPUT_VARIABLE _platlib OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT _platlib)
    set(_platlib "${Python3_SITEARCH}")
  endif()
  set(RIGMAP_PYTHON_INSTALL_DIR "${_platlib}")
endif()
set(RIGMAP_PYTHON_INSTALL_DIR "${RIGMAP_PYTHON_INSTALL_DIR}" CACHE PATH
    "Where `make install-python` puts the module (the interpreter's site-packages)")
install(TARGETS rigmap_python LIBRARY DESTINATION "${RIGMAP_PYTHON_INSTALL_DIR}" COMPONENT python)
