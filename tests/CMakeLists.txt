find_package(GTest REQUIRED)
include(GoogleTest)

# Unit tests of the single-bridge library: every tests/capillary/test_*.cpp.
file(GLOB CAPILLARY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/capillary/test_*.cpp)
# The settings of fix liquid/bridge need no LIGGGHTS: their parser is tested
# here too, with the doc page it must agree with, and so is the neighbour
# reach the fix sizes (liquid_neighbour_reach.h).
add_executable(test_capillary ${CAPILLARY_TESTS} ${PROJECT_SOURCE_DIR}/src/fix_liquid_bridge_settings.cpp
               ${PROJECT_SOURCE_DIR}/src/liquid_neighbour_reach.cpp)
target_include_directories(test_capillary PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(test_capillary PRIVATE LIQUID_DOC_DIR="${PROJECT_SOURCE_DIR}/doc")
target_link_libraries(test_capillary PRIVATE capillary GTest::gtest_main)
target_compile_options(test_capillary PRIVATE ${LIQUID_WARNINGS})
gtest_discover_tests(test_capillary DISCOVERY_TIMEOUT 60)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/calculator/CMakeLists.txt)
  add_subdirectory(calculator)
endif()
if(LIQUID_BUILD_LIGGGHTS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/liggghts/CMakeLists.txt)
  add_subdirectory(liggghts)
endif()
add_subdirectory(post)
add_subdirectory(docs)
add_subdirectory(bench)
if(LIQUID_BUILD_LIGGGHTS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/decks/CMakeLists.txt)
  add_subdirectory(decks)
endif()
# libFuzzer targets (tests/fuzz/README.md), only with -DLIQUID_FUZZ=ON
# (tools/test.sh --sanitize).
if(LIQUID_FUZZ)
  add_subdirectory(fuzz)
endif()
