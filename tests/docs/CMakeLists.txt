# docs.examples: the sh and python examples of docs/api.md and docs/client.md run against a real wgserverd on
# a loopback port (tests/docs/run_examples.py; the markers are described in docs/testing.md).
add_test(NAME docs.examples
         COMMAND ${WG_DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/run_examples.py
                 --wgserverd $<TARGET_FILE:wgserverd> --web-root ${PROJECT_SOURCE_DIR}/web
                 --pythonpath ${PROJECT_SOURCE_DIR}/python --python ${WG_DEBIAN_PYTHON3}
                 --path $<TARGET_FILE_DIR:wgclient> --path $<TARGET_FILE_DIR:wgserverd> --path $<TARGET_FILE_DIR:wgsim>
                 --root ${PROJECT_SOURCE_DIR}
                 ${PROJECT_SOURCE_DIR}/docs/api.md ${PROJECT_SOURCE_DIR}/docs/client.md)
set_tests_properties(docs.examples PROPERTIES
  TIMEOUT 300
  PROCESSORS 2
  LABELS "docs")

# docs.server_layout: docs/server.md, Layout (server/), names every file of server/src under its folder's
# heading, and only files that exist (tests/docs/check_layout.py).
add_test(NAME docs.server_layout
         COMMAND ${WG_DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_layout.py
                 --doc ${PROJECT_SOURCE_DIR}/docs/server.md --heading "## Layout (server/)"
                 --root ${PROJECT_SOURCE_DIR}/server --sources src)
set_tests_properties(docs.server_layout PROPERTIES LABELS "docs")
