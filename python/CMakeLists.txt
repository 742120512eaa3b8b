# Python bindings (issue 21): the package `itmnav` (python/itmnav) around the extension _itmnav,
# for Debian's /usr/bin/python3 (the interpreter python3-numpy and python3-pytest serve).
set(PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the bindings are built for")
find_package(pybind11 2.10 CONFIG REQUIRED)
pybind11_add_module(_itmnav src/module.cpp src/convert.cpp)
target_link_libraries(_itmnav PRIVATE itmnav_cli_config itmnav::itmnav)
itmnav_target_defaults(_itmnav)
set(ITMNAV_PYTHON_DIR ${PROJECT_BINARY_DIR}/python CACHE INTERNAL "")
set_target_properties(_itmnav PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${ITMNAV_PYTHON_DIR}/itmnav)
configure_file(itmnav/__init__.py ${ITMNAV_PYTHON_DIR}/itmnav/__init__.py COPYONLY)

# Where /usr/bin/python3 looks for packages (Debian: /usr/local/lib/python3/dist-packages for a
# local install); override with -DITMNAV_PYTHON_INSTALL_DIR=...
execute_process(COMMAND ${PYTHON_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
                OUTPUT_VARIABLE ITMNAV_PYTHON_SITE OUTPUT_STRIP_TRAILING_WHITESPACE)
set(ITMNAV_PYTHON_INSTALL_DIR "${ITMNAV_PYTHON_SITE}" CACHE PATH "Where `cmake --install` puts the itmnav Python package")
install(TARGETS _itmnav LIBRARY DESTINATION ${ITMNAV_PYTHON_INSTALL_DIR}/itmnav)
install(FILES itmnav/__init__.py DESTINATION ${ITMNAV_PYTHON_INSTALL_DIR}/itmnav)

if(ITMNAV_BUILD_TESTS)
  add_test(NAME PythonBindings COMMAND ${PYTHON_EXECUTABLE} -m pytest -q -rs -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(PythonBindings PROPERTIES TIMEOUT 900
    ENVIRONMENT "PYTHONPATH=${ITMNAV_PYTHON_DIR};ITMNAV_SHARED_DATA=${PROJECT_SOURCE_DIR}/../shared/data;ITMNAV_CLI=$<TARGET_FILE:itmnav>;ITMNAV_BUILD_DIR=${PROJECT_BINARY_DIR}")
endif()
