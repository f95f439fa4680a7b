# bench_report_pytest: the parser and report of the sheared benchmark
# (bench/shear_report.py, used by tools/bench.sh), on captured LIGGGHTS output.
# Needs only the system python with pytest; runs no simulation.
if(DEFINED Python3_EXECUTABLE AND EXISTS "${Python3_EXECUTABLE}")
  set(_bench_python "${Python3_EXECUTABLE}")
else()
  find_program(_bench_python NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
endif()
if(_bench_python)
  add_test(NAME bench_report_pytest
           COMMAND "${_bench_python}" -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(bench_report_pytest PROPERTIES ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1"
                       TIMEOUT 120 LABELS bench)
else()
  message(WARNING "tests/bench: no python3 found; bench_report_pytest not registered")
endif()
