# The single-bridge physics library: no LIGGGHTS, only the C++ standard library
# and Eigen. Every .cpp in this folder is part of it.
file(GLOB CAPILLARY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(capillary STATIC ${CAPILLARY_SOURCES})
target_include_directories(capillary PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(capillary PUBLIC Eigen3::Eigen)
target_compile_options(capillary PRIVATE ${LIQUID_WARNINGS})

# Fingerprint of what determines the bytes of a built Young-Laplace table
# node (laplace_table.cpp, on-disk node cache): the sources that compute it,
# the compiler and its flags. A change to any of them reconfigures and gives
# new cache file names, so a cached node is always the one this build would
# compute (doc/capillary_young_laplace.md, "Cache").
set(LIQUID_TABLE_SOURCES bridge.h laplace_table.h laplace_table.cpp young_laplace.h
    young_laplace.cpp toroidal.h toroidal.cpp)
set(liquid_table_fingerprint "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} ${CMAKE_CXX_FLAGS}")
string(TOUPPER "${CMAKE_BUILD_TYPE}" liquid_build_type)
string(APPEND liquid_table_fingerprint " ${CMAKE_CXX_FLAGS_${liquid_build_type}} sanitize=${LIQUID_SANITIZE}")
foreach(source IN LISTS LIQUID_TABLE_SOURCES)
  file(SHA256 ${CMAKE_CURRENT_SOURCE_DIR}/${source} source_hash)
  string(APPEND liquid_table_fingerprint " ${source_hash}")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${source})
endforeach()
string(SHA256 liquid_table_fingerprint "${liquid_table_fingerprint}")
set_source_files_properties(laplace_table.cpp PROPERTIES
  COMPILE_DEFINITIONS "LIQUID_TABLE_BUILD_HASH=\"${liquid_table_fingerprint}\"")
