# reliability.*: the attack scripts of scripts/reliability in their smoke form, against a real wgserverd.
add_test(NAME reliability.memory_attack.smoke
         COMMAND ${WG_DEBIAN_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/reliability/memory_attack.py --smoke
                 --wgserverd $<TARGET_FILE:wgserverd>)
set_tests_properties(reliability.memory_attack.smoke PROPERTIES
  TIMEOUT 120
  LABELS "reliability")
