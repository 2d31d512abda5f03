# Fuzz targets (libFuzzer, clang) for every parser of files and of the run config: scenario,
# blade and aircraft YAML, C81 airfoil tables. Built by the main build as an external project
# (clang with -fsanitize=fuzzer,address,undefined); run for a bounded time by ctest (label fuzz)
# and for as long as you like by hand:
#   build/fuzz/fuzz_scenario -max_total_time=600 build/fuzz/corpus/scenario deploy/scenarios
cmake_minimum_required(VERSION 3.25)
project(heliflex_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json REQUIRED)
set(SRC ${CMAKE_CURRENT_SOURCE_DIR}/../..)
set(SAN -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -g -O1)
# The parsers under test, compiled with the sanitizers and coverage instrumentation.
add_library(parsers STATIC
  ${SRC}/common/yaml_fields.cpp ${SRC}/common/schema.cpp ${SRC}/common/config_schemas.cpp
  ${SRC}/common/scenario.cpp ${SRC}/common/control_schedule.cpp ${SRC}/common/data_dir.cpp ${SRC}/common/atmosphere.cpp
  ${SRC}/services/models/two_mass.cpp
  ${SRC}/services/rotor/model/blade.cpp ${SRC}/services/rotor/model/airfoil_table.cpp
  ${SRC}/services/airframe/model/aircraft_file.cpp ${SRC}/services/airframe/model/airframe.cpp)
target_compile_options(parsers PRIVATE -fsanitize=fuzzer-no-link,address,undefined
  -fno-sanitize-recover=undefined -g -O1)
target_include_directories(parsers PUBLIC ${SRC}/common ${SRC}/services/models ${SRC}/services/rotor/model
  ${SRC}/services/airframe/model)
target_link_libraries(parsers PUBLIC yaml-cpp spdlog::spdlog Eigen3::Eigen nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
foreach(t scenario blade aircraft c81)
  add_executable(fuzz_${t} fuzz_target.cpp)
  string(TOUPPER ${t} T)
  target_compile_definitions(fuzz_${t} PRIVATE HELIFLEX_FUZZ_${T})
  target_compile_options(fuzz_${t} PRIVATE ${SAN})
  target_link_options(fuzz_${t} PRIVATE ${SAN})
  target_link_libraries(fuzz_${t} PRIVATE parsers)
endforeach()
