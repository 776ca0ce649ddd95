# python.client: the Python client (python/wetgran) run by Debian's python3 (pandas, when installed, for
# as_frame) against a real wgserverd on a loopback port. See docs/client.md, Python.
add_test(NAME python.client
         COMMAND ${WG_DEBIAN_PYTHON3} -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR} -v)
set_tests_properties(python.client PROPERTIES
  ENVIRONMENT "WGSERVERD=$<TARGET_FILE:wgserverd>;PYTHONPATH=${PROJECT_SOURCE_DIR}/python:${CMAKE_CURRENT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1"
  TIMEOUT 300
  PROCESSORS 2
  LABELS "python")
