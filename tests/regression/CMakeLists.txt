# The regression reference: fixed inputs (cases.json) rerun with this build's wgsim and compared with the
# committed results (reference/), docs/testing.md. Regenerate with scripts/update-regression-reference.sh.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME regression.reference
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check.py --wgsim $<TARGET_FILE:wgsim>)
set_tests_properties(regression.reference PROPERTIES LABELS regression TIMEOUT 300)
