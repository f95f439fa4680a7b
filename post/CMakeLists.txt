# Post-processing: the continuum solver liquid-continuum (C++17, Eigen 3).
# The Python tools in this folder need no build step.
# Expects Eigen3::Eigen (find_package(Eigen3 REQUIRED NO_MODULE) at top level);
# finds it itself when this folder is configured on its own.
if(NOT TARGET Eigen3::Eigen)
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
endif()
if(NOT DEFINED LIQUID_WARNINGS)
  set(LIQUID_WARNINGS -Wall -Wextra)
endif()

# Header-only solver core, shared by the program and its unit test.
add_library(liquid_continuum_core INTERFACE)
target_include_directories(liquid_continuum_core INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/liquid_continuum)
target_link_libraries(liquid_continuum_core INTERFACE Eigen3::Eigen)
target_compile_features(liquid_continuum_core INTERFACE cxx_std_17)

add_executable(liquid-continuum liquid_continuum/continuum_solver.cpp)
target_link_libraries(liquid-continuum PRIVATE liquid_continuum_core)
target_compile_options(liquid-continuum PRIVATE ${LIQUID_WARNINGS})
set_target_properties(liquid-continuum PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
