# Tests of the post-processing tools (post/):
#   post_pytest           all tests/post/test_*.py with the system python; the solver
#                         binary is passed in $LIQUID_CONTINUUM
#   test_continuum_core   GoogleTest of the solver core (post/liquid_continuum/*.h)
# Needs the liquid-continuum target (add_subdirectory(post) before tests/).

# The python with Debian's numpy/scipy/matplotlib/pytest: the first python3 on
# PATH may be another interpreter without them. Python3_EXECUTABLE (passed by
# tools/common.sh) wins; else /usr/bin/python3; else any python3.
if(DEFINED Python3_EXECUTABLE AND EXISTS "${Python3_EXECUTABLE}")
  set(LIQUID_POST_PYTHON "${Python3_EXECUTABLE}")
else()
  find_program(SYSTEM_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(NOT SYSTEM_PYTHON3)
    find_program(SYSTEM_PYTHON3 NAMES python3)
  endif()
  set(LIQUID_POST_PYTHON "${SYSTEM_PYTHON3}")
endif()

if(NOT TARGET liquid-continuum)
  message(WARNING "tests/post: no liquid-continuum target (add_subdirectory(post) first); "
                  "the solver-binary tests will be skipped")
endif()

if(LIQUID_POST_PYTHON)
  execute_process(COMMAND "${LIQUID_POST_PYTHON}" -c "import numpy, scipy, matplotlib, pytest"
                  RESULT_VARIABLE _post_py_ok OUTPUT_QUIET ERROR_QUIET)
  if(NOT _post_py_ok EQUAL 0)
    message(WARNING "tests/post: ${LIQUID_POST_PYTHON} lacks numpy/scipy/matplotlib/pytest "
                    "(apt-get install python3-numpy python3-scipy python3-matplotlib python3-pytest); "
                    "post_pytest will fail")
  endif()
  set(_post_env "MPLBACKEND=Agg" "PYTHONDONTWRITEBYTECODE=1")
  if(TARGET liquid-continuum)
    list(APPEND _post_env "LIQUID_CONTINUUM=$<TARGET_FILE:liquid-continuum>")
  endif()
  if(TARGET liquid-bridge-calc)
    list(APPEND _post_env "LIQUID_BRIDGE_CALC=$<TARGET_FILE:liquid-bridge-calc>")
  endif()
  add_test(NAME post_pytest
           COMMAND "${LIQUID_POST_PYTHON}" -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(post_pytest PROPERTIES ENVIRONMENT "${_post_env}" TIMEOUT 1200 LABELS post)
else()
  message(WARNING "tests/post: no python3 found; post_pytest not registered")
endif()

if(TARGET liquid_continuum_core)
  if(NOT TARGET GTest::gtest_main)
    find_package(GTest REQUIRED)
  endif()
  include(GoogleTest)
  add_executable(test_continuum_core test_continuum_core.cpp)
  target_link_libraries(test_continuum_core PRIVATE liquid_continuum_core GTest::gtest_main)
  if(DEFINED LIQUID_WARNINGS)
    target_compile_options(test_continuum_core PRIVATE ${LIQUID_WARNINGS})
  else()
    target_compile_options(test_continuum_core PRIVATE -Wall -Wextra)
  endif()
  gtest_discover_tests(test_continuum_core DISCOVERY_TIMEOUT 60 PROPERTIES LABELS post)
endif()
