# python.client: the Python client (python/wetgran) run by Debian's python3 (pandas, when installed, for
# as_frame) against a real wgserverd on a loopback port. See docs/client.md, Python.
find_program(WG_DEBIAN_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT WG_DEBIAN_PYTHON3)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  set(WG_DEBIAN_PYTHON3 ${Python3_EXECUTABLE})
endif()
add_test(NAME python.client
         COMMAND ${WG_DEBIAN_PYTHON3} -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR} -v)
set_tests_properties(python.client PROPERTIES
  ENVIRONMENT "WGSERVERD=$<TARGET_FILE:wgserverd>;PYTHONPATH=${PROJECT_SOURCE_DIR}/python:${CMAKE_CURRENT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1"
  TIMEOUT 300
  PROCESSORS 2
  LABELS "python")
