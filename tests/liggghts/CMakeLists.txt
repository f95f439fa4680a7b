# LIGGGHTS-level tests: decks run under mpirun by pytest (system python).
find_program(SYSTEM_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(SYSTEM_LIGGGHTS NAMES liggghts PATHS /usr/bin)
set(LIGGGHTS_TEST_ENV
  LIQUID_EXE=$<TARGET_FILE:liggghts-liquid>
  LIQUID_CALC=$<TARGET_FILE:liquid-bridge-calc>
  SYSTEM_LIGGGHTS=${SYSTEM_LIGGGHTS}
  MPIEXEC=${MPIEXEC_EXECUTABLE}
  PYTHONDONTWRITEBYTECODE=1)

foreach(name foundation bridge_mechanics bad_input conservation wedge_periodic)
  add_test(NAME liggghts_${name}
    COMMAND ${SYSTEM_PYTHON3} -m pytest -q -p no:cacheprovider
            ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py)
  set_tests_properties(liggghts_${name} PROPERTIES
    ENVIRONMENT "${LIGGGHTS_TEST_ENV}" TIMEOUT 1500)
endforeach()
