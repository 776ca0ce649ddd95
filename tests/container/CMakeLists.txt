# The container image's build stage, checked without podman: the tree configures from the paths the
# Dockerfile copies, with its options (tests off) and without the test tooling (docs/container.md).
# The full image build is scripts/test-container.sh (not in CTest: minutes of compiling).
add_test(NAME container.configure_tests_off
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/configure-like-image.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/configure-like-image)
set_tests_properties(container.configure_tests_off PROPERTIES TIMEOUT 300 LABELS "container")
