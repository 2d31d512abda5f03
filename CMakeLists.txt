cmake_minimum_required(VERSION 3.25)
project(heliflex VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

# Tests, benchmarks and fuzzers are options: an embedding project needs none of their tools.
# deploy/test.sh turns them on.
option(HELIFLEX_BUILD_TESTS "unit, validation and integration tests (GoogleTest)" OFF)
option(HELIFLEX_BUILD_BENCHMARKS "benchmarks (Google Benchmark)" OFF)
option(HELIFLEX_BUILD_FUZZERS "libFuzzer targets of the parsers (clang)" OFF)
option(BUILD_SHARED_LIBS "build heliflex's libraries shared" ON)

include(GNUInstallDirs)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# Installed programs and libraries find heliflex's libraries beside them.
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
if(HELIFLEX_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(HELIFLEX_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
find_program(FASTDDSGEN fastddsgen REQUIRED)

# Warnings for our own code only (generated code gets its own, quieter target). Calls within a
# shared library are not interposable (as in a static build: inlining across functions stays).
set(HELIFLEX_WARNINGS -Wall -Wextra -Wpedantic -fno-semantic-interposition)

# The data in a build tree where the programs look for them (heliflex/data_dir.hpp):
# build/share/heliflex/* are links into deploy/ and idl/; an install copies them.
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/share/heliflex)
foreach(d aircraft airfoils profiles scenarios sticks)
  file(CREATE_LINK ${CMAKE_SOURCE_DIR}/deploy/${d} ${CMAKE_BINARY_DIR}/share/heliflex/${d} SYMBOLIC)
endforeach()
file(CREATE_LINK ${CMAKE_SOURCE_DIR}/idl ${CMAKE_BINARY_DIR}/share/heliflex/idl SYMBOLIC)

# ---- build id (git describe, dirty flag) for --version and report.json, at every build ----
set(HELIFLEX_BUILD_ID_HEADER ${CMAKE_BINARY_DIR}/generated/build_id/heliflex_build_id.hpp)
add_custom_target(heliflex_build_id ALL
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${HELIFLEX_BUILD_ID_HEADER}
          -P ${CMAKE_SOURCE_DIR}/cmake/build_id.cmake
  BYPRODUCTS ${HELIFLEX_BUILD_ID_HEADER}
  COMMENT "build id")

# ---- topic types generated from idl/ at build time (nothing generated is committed) ----
set(IDL_OUT ${CMAKE_BINARY_DIR}/generated/heliflex_idl)
file(MAKE_DIRECTORY ${IDL_OUT})
set(IDL_FILE ${CMAKE_SOURCE_DIR}/idl/heliflex.idl)
set(IDL_GENERATED
    ${IDL_OUT}/heliflex.h ${IDL_OUT}/heliflex.cxx
    ${IDL_OUT}/heliflexPubSubTypes.h ${IDL_OUT}/heliflexPubSubTypes.cxx)
add_custom_command(
  OUTPUT ${IDL_GENERATED}
  COMMAND ${FASTDDSGEN} -replace -d ${IDL_OUT} ${IDL_FILE}
  DEPENDS ${IDL_FILE}
  COMMENT "fastddsgen: generating topic types from idl/heliflex.idl"
  VERBATIM)
add_library(heliflex_idl STATIC ${IDL_GENERATED})
target_include_directories(heliflex_idl SYSTEM PUBLIC ${IDL_OUT})
target_link_libraries(heliflex_idl PUBLIC fastrtps fastcdr)
set_target_properties(heliflex_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_subdirectory(common)
add_subdirectory(services)
add_subdirectory(tests/support)

if(HELIFLEX_BUILD_TESTS OR HELIFLEX_BUILD_BENCHMARKS OR HELIFLEX_BUILD_FUZZERS)
  enable_testing()
  add_subdirectory(tests)
endif()

include(cmake/install.cmake)
