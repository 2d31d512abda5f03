set(HELIFLEX_TEST_TMP ${CMAKE_BINARY_DIR}/test-tmp)
file(MAKE_DIRECTORY ${HELIFLEX_TEST_TMP})

if(HELIFLEX_BUILD_TESTS)
include(GoogleTest)

# A GoogleTest binary of in-process tests: heliflex_gtest(TARGET LABEL L TIMEOUT S LINK libs...
# SOURCES files...) builds it with the warnings and HELIFLEX_SOURCE_DIR (tests read the tree's
# data files by it) and registers each test with ctest under the label.
function(heliflex_gtest target)
  cmake_parse_arguments(T "" "LABEL;TIMEOUT" "LINK;SOURCES" ${ARGN})
  add_executable(${target} ${T_SOURCES})
  target_link_libraries(${target} PRIVATE ${T_LINK} GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE HELIFLEX_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_compile_options(${target} PRIVATE ${HELIFLEX_WARNINGS})
  gtest_discover_tests(${target} PROPERTIES ENVIRONMENT HELIFLEX_PLACEMENT=off LABELS ${T_LABEL} TIMEOUT ${T_TIMEOUT})
endfunction()

heliflex_gtest(unit_tests LABEL unit TIMEOUT 60 LINK heliflex_models
  SOURCES unit/config_test.cpp unit/controls_test.cpp unit/report_test.cpp
  unit/blade_file_test.cpp unit/airfoil_table_test.cpp unit/multiblade_test.cpp
  unit/schema_test.cpp unit/recorder_test.cpp unit/state_test.cpp unit/envelope_test.cpp)

# The topic table against make-certs.sh and idl/README.md (header only: no DDS linked).
heliflex_gtest(topology_tests LABEL unit TIMEOUT 60 SOURCES unit/topology_test.cpp)
target_include_directories(topology_tests PRIVATE ${CMAKE_SOURCE_DIR}/common/dds ${CMAKE_SOURCE_DIR}/common)

heliflex_gtest(message_fields_tests LABEL unit TIMEOUT 60 LINK heliflex_dds
  SOURCES unit/message_fields_test.cpp)
heliflex_gtest(min_separation_filter_tests LABEL unit TIMEOUT 60 LINK heliflex_dds
  SOURCES unit/min_separation_filter_test.cpp)

# heliflex-bridge's codecs: geodesy, FlightGear's native FDM, DIS (no DDS linked).
heliflex_gtest(bridge_codec_tests LABEL unit TIMEOUT 60 LINK heliflex_bridge_codec
  SOURCES unit/bridge_test.cpp)

# Live and replayed controls, heliflex-stick's script and device mapping (SDL's virtual joystick).
heliflex_gtest(pilot_tests LABEL unit TIMEOUT 60 LINK heliflex_stick SOURCES unit/pilot_test.cpp)

heliflex_gtest(validation_tests LABEL validation TIMEOUT 120 LINK heliflex_models
  SOURCES validation/two_mass_test.cpp validation/modes_test.cpp
  validation/airframe_test.cpp validation/rotor_numerics_test.cpp validation/kinematics_test.cpp
  validation/loads_test.cpp validation/elastic_rotor_test.cpp validation/rotor_aero_test.cpp
  validation/trim_test.cpp validation/leishman_beddoes_test.cpp
  validation/peters_he_test.cpp validation/atmosphere_test.cpp validation/section_test.cpp
  validation/wake_curvature_test.cpp validation/flight_modes_test.cpp)

# Tests that start real processes (tests/support/process.hpp): the binaries they run are built
# first; their temporary folders are under HELIFLEX_TEST_TMP.
function(heliflex_process_tests target)
  add_executable(${target} ${ARGN})
  target_include_directories(${target} PRIVATE support)
  target_compile_definitions(${target} PRIVATE
    HELIFLEX_BIN_DIR="${CMAKE_BINARY_DIR}/bin" HELIFLEX_TEST_TMP="${HELIFLEX_TEST_TMP}"
    HELIFLEX_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_link_libraries(${target} PRIVATE heliflex_shell heliflex_testing GTest::gtest_main
    nlohmann_json::nlohmann_json)
  target_compile_options(${target} PRIVATE ${HELIFLEX_WARNINGS})
  add_dependencies(${target} heliflex-supervisor heliflex-rotor heliflex-airframe
    heliflex-controls heliflex-monitor heliflex-sim heliflex-modes heliflex-section heliflex-probe
    heliflex-qos-reader heliflex-stick heliflex-view heliflex-bridge heliflex-relay)
endfunction()

heliflex_process_tests(integration_tests integration/lockstep_test.cpp
  integration/modes_cli_test.cpp integration/trim_dds_test.cpp integration/pilot_test.cpp
  integration/checkpoint_test.cpp)
gtest_discover_tests(integration_tests PROPERTIES ENVIRONMENT HELIFLEX_PLACEMENT=off LABELS integration TIMEOUT 240)

# Observers and fault exits, serial: they measure how fast every process is gone after a
# fault, which a second test's processes on the 2-core machine delay by seconds.
heliflex_process_tests(observer_tests integration/observer_test.cpp)
gtest_discover_tests(observer_tests PROPERTIES ENVIRONMENT HELIFLEX_PLACEMENT=off LABELS integration TIMEOUT 240 RUN_SERIAL ON)

# deploy/run.sh as a user runs it (--realtime, --pin), on domain 165. Serial: as root its
# services run SCHED_FIFO pinned to CPUs, which starves a test beside it (in one full ctest
# run, 2026-12-17, this test's run.sh and Lockstep.InterruptedSupervisorStopsEveryone beside it
# both hung to their 120 s deadlines; each passes alone and the two passed 4 of 4 times together).
add_test(NAME deploy.run_sh
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/run_sh_test.sh ${CMAKE_SOURCE_DIR} 165)
set_tests_properties(deploy.run_sh PROPERTIES LABELS integration TIMEOUT 180 RUN_SERIAL ON)

# deploy/plot.sh (and --compare) and deploy/plot-trim.sh on short heliflex-sim runs (gnuplot).
add_test(NAME deploy.plot_sh
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/plot_sh_test.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(deploy.plot_sh PROPERTIES LABELS integration TIMEOUT 120)

# Security and input-rejection tests, serial: DDS Security's start-up (handshakes, key
# exchange) is the part of Fast DDS 2.9.1 that fails under load (README "Security").
heliflex_process_tests(security_tests integration/security_test.cpp)
target_link_libraries(security_tests PRIVATE PkgConfig::HTTPLIB)
gtest_discover_tests(security_tests PROPERTIES ENVIRONMENT HELIFLEX_PLACEMENT=off LABELS integration TIMEOUT 240
  RUN_SERIAL ON)

heliflex_gtest(alloc_tests LABEL unit TIMEOUT 60 LINK heliflex_models SOURCES unit/no_alloc_test.cpp)

heliflex_gtest(dds_unit_tests LABEL unit TIMEOUT 60 LINK heliflex_dds SOURCES unit/stale_shm_test.cpp
  unit/placement_test.cpp)

# heliflex-qos-reader: a foreign Fast DDS subscriber with any reader QoS (observer tests).
add_executable(heliflex-qos-reader support/qos_reader_main.cpp)
target_link_libraries(heliflex-qos-reader PRIVATE heliflex_dds nlohmann_json::nlohmann_json)
target_compile_options(heliflex-qos-reader PRIVATE ${HELIFLEX_WARNINGS})

# heliflex-cyclone-reader: an outside subscriber of another DDS implementation (Cyclone DDS C
# API, cyclonedds-dev and cyclonedds-tools from Debian, test-only; deploy/setup.sh installs them).
find_package(CycloneDDS QUIET)
if(CycloneDDS_FOUND)
  enable_language(C)
  idlc_generate(TARGET heliflex_cyclone_types FILES ${CMAKE_SOURCE_DIR}/idl/heliflex.idl)
  add_executable(heliflex-cyclone-reader support/cyclone_reader.c)
  target_link_libraries(heliflex-cyclone-reader PRIVATE heliflex_cyclone_types CycloneDDS::ddsc)
  target_compile_options(heliflex-cyclone-reader PRIVATE -Wall -Wextra)
  set_target_properties(heliflex-cyclone-reader PROPERTIES RUNTIME_OUTPUT_DIRECTORY
    ${CMAKE_BINARY_DIR}/bin)
  add_dependencies(observer_tests heliflex-cyclone-reader)
else()
  message(STATUS "Cyclone DDS not found: the foreign-vendor reader tests are skipped")
endif()

# heliflex-probe: tests/support/CMakeLists.txt (installed with the run fixture).

# Multi-host tests: each process in its own network namespace (needs root; skipped otherwise).
foreach(mode udp discovery-server secure link-down kill-host)
  add_test(NAME netns.${mode}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/netns_test.sh ${mode} ${CMAKE_BINARY_DIR}/bin
      ${CMAKE_SOURCE_DIR} ${HELIFLEX_TEST_TMP}/netns.${mode})
  set_tests_properties(netns.${mode} PROPERTIES LABELS "integration;netns" TIMEOUT 240
    SKIP_RETURN_CODE 77)
  if(mode STREQUAL secure)
    set_tests_properties(netns.${mode} PROPERTIES RUN_SERIAL ON)
  endif()
endforeach()

# An outside CMake project against an installed heliflex: find_package(heliflex), a rotor
# stepped, and a run fixture test (tests/consumer).
add_test(NAME install.consumer
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.sh ${CMAKE_BINARY_DIR}
    ${CMAKE_CURRENT_SOURCE_DIR}/consumer ${HELIFLEX_TEST_TMP}/install.consumer 202)
set_tests_properties(install.consumer PROPERTIES LABELS integration TIMEOUT 400)

# The layering: common/ includes and links nothing of services/.
add_test(NAME structure.common_independent
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/structure/common_independent_test.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(structure.common_independent PROPERTIES LABELS unit)
add_test(NAME structure.observers_link_no_model
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/structure/observers_link_no_model_test.sh
          ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR})
set_tests_properties(structure.observers_link_no_model PROPERTIES LABELS unit)
endif()

if(HELIFLEX_BUILD_BENCHMARKS)
# LD_PRELOAD shim of tests/bench/frozen_peer.sh (a process frozen holding a shared-memory lock).
add_library(heliflex_freeze_shim MODULE bench/freeze_shim.cpp)
target_link_libraries(heliflex_freeze_shim PRIVATE ${CMAKE_DL_LIBS})
target_compile_options(heliflex_freeze_shim PRIVATE ${HELIFLEX_WARNINGS})
set_target_properties(heliflex_freeze_shim PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
add_executable(lockstep_bench bench/lockstep_bench.cpp)
target_include_directories(lockstep_bench PRIVATE support)
target_compile_definitions(lockstep_bench PRIVATE HELIFLEX_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
target_link_libraries(lockstep_bench PRIVATE heliflex_models heliflex_dds)
target_compile_options(lockstep_bench PRIVATE ${HELIFLEX_WARNINGS})
add_dependencies(lockstep_bench heliflex-supervisor heliflex-rotor heliflex-airframe heliflex-controls heliflex-monitor)

add_executable(dds_pingpong_bench bench/dds_pingpong_bench.cpp)
target_include_directories(dds_pingpong_bench PRIVATE support)
target_compile_definitions(dds_pingpong_bench PRIVATE HELIFLEX_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
target_link_libraries(dds_pingpong_bench PRIVATE heliflex_dds)
target_compile_options(dds_pingpong_bench PRIVATE ${HELIFLEX_WARNINGS})
# The bench itself is run by hand; this runs every configuration and every matched-reader count
# once, briefly (domains 224-230).
add_test(NAME bench.dds_pingpong_every_configuration
         COMMAND dds_pingpong_bench --round-trips 200 --repeats 1 --writes 200 --domain 224)
set_tests_properties(bench.dds_pingpong_every_configuration PROPERTIES LABELS integration TIMEOUT 120)
# observer_bench.sh briefly, with --scenario and a Cyclone DDS reader (domains 231-232): each
# condition's run must end ok with a CTR, and fly the scenario given.
add_test(NAME bench.observer_bench_runs
         COMMAND ${CMAKE_COMMAND} -E env "HELIFLEX_OBSERVER_CONDITIONS=none cyclone"
                 ${CMAKE_SOURCE_DIR}/tests/bench/observer_bench.sh --runs 1 --domain 231
                 --bin ${CMAKE_BINARY_DIR}/bin --scenario ${CMAKE_SOURCE_DIR}/deploy/scenarios/two-mass.yaml)
set_tests_properties(bench.observer_bench_runs PROPERTIES LABELS integration TIMEOUT 120
                     FAIL_REGULAR_EXPRESSION "nan|failed|exited at its start|scenario .s.yaml.")

add_executable(pilot_latency_bench bench/pilot_latency_bench.cpp)
target_link_libraries(pilot_latency_bench PRIVATE heliflex_shell)
target_compile_options(pilot_latency_bench PRIVATE ${HELIFLEX_WARNINGS})

add_executable(modes_bench bench/modes_bench.cpp)
target_compile_definitions(modes_bench PRIVATE HELIFLEX_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(modes_bench PRIVATE heliflex_rotor_model benchmark::benchmark)
target_compile_options(modes_bench PRIVATE ${HELIFLEX_WARNINGS})

add_executable(airframe_bench bench/airframe_bench.cpp)
target_compile_definitions(airframe_bench PRIVATE HELIFLEX_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(airframe_bench PRIVATE heliflex_airframe_model benchmark::benchmark)
target_compile_options(airframe_bench PRIVATE ${HELIFLEX_WARNINGS})

add_executable(rotor_bench bench/rotor_bench.cpp)
target_compile_definitions(rotor_bench PRIVATE HELIFLEX_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(rotor_bench PRIVATE heliflex_rotor_model)
target_compile_options(rotor_bench PRIVATE ${HELIFLEX_WARNINGS})
add_executable(checkpoint_bench bench/checkpoint_bench.cpp)
target_compile_definitions(checkpoint_bench PRIVATE HELIFLEX_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(checkpoint_bench PRIVATE heliflex_models)
target_compile_options(checkpoint_bench PRIVATE ${HELIFLEX_WARNINGS})
endif()

if(HELIFLEX_BUILD_FUZZERS)
# Fuzz targets (tests/fuzz): a clang + libFuzzer build beside the main one, run for a bounded
# time by ctest (label fuzz). deploy/setup.sh installs clang and libclang-rt-14-dev.
find_program(CLANGXX NAMES clang++ clang++-14)
set(HELIFLEX_FUZZ_OK OFF)
if(CLANGXX)
  execute_process(COMMAND ${CLANGXX} -print-resource-dir OUTPUT_VARIABLE CLANG_RES
    OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(EXISTS "${CLANG_RES}/lib/linux/libclang_rt.fuzzer-x86_64.a")
    set(HELIFLEX_FUZZ_OK ON)
  endif()
endif()
set(HELIFLEX_FUZZ_SECONDS 8 CACHE STRING "seconds of fuzzing per target in ctest")
if(HELIFLEX_FUZZ_OK)
  include(ExternalProject)
  ExternalProject_Add(heliflex_fuzz
    SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/fuzz
    BINARY_DIR ${CMAKE_BINARY_DIR}/fuzz
    CMAKE_ARGS -DCMAKE_CXX_COMPILER=${CLANGXX} -DCMAKE_BUILD_TYPE=None
      -DCMAKE_CXX_COMPILER_LAUNCHER=${CCACHE_PROGRAM}
    BUILD_COMMAND ${CMAKE_COMMAND} --build . -j2
    INSTALL_COMMAND ""
    BUILD_ALWAYS ON)
  foreach(t scenario blade aircraft c81)
    set(seeds ${CMAKE_SOURCE_DIR}/deploy/aircraft)
    if(t STREQUAL scenario)
      set(seeds ${CMAKE_SOURCE_DIR}/deploy/scenarios)
    elseif(t STREQUAL c81)
      set(seeds ${CMAKE_SOURCE_DIR}/deploy/airfoils)
    endif()
    add_test(NAME fuzz.${t} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzz.sh
      ${CMAKE_BINARY_DIR}/fuzz/fuzz_${t} ${HELIFLEX_FUZZ_SECONDS} ${HELIFLEX_TEST_TMP}/fuzz.${t}
      ${seeds} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions/${t})
    # Serial: four sanitizer processes at full speed would starve the timing-sensitive
    # multi-process tests beside them on a 2-core machine.
    set_tests_properties(fuzz.${t} PROPERTIES LABELS fuzz TIMEOUT 120 RUN_SERIAL ON)
  endforeach()
else()
  message(WARNING "clang++ with libFuzzer not found: fuzz targets not built (deploy/setup.sh "
                  "installs clang and libclang-rt-14-dev)")
  add_test(NAME fuzz.unavailable COMMAND sh -c "echo 'clang/libFuzzer missing: run deploy/setup.sh'; exit 77")
  set_tests_properties(fuzz.unavailable PROPERTIES LABELS fuzz SKIP_RETURN_CODE 77)
endif()
endif()

# The process tests below need the test helpers above (HELIFLEX_BUILD_TESTS): a build of the
# benchmarks or fuzzers alone configures without them.
if(HELIFLEX_BUILD_TESTS)
# heliflex-bridge beside a real-time run: FlightGear packets and DIS PDUs received on loopback,
# decoded by the test, by tshark (Debian) and by the Open-DIS project's JavaScript decoder (npm
# open-dis, fetched at build time by npm ci as the view's plotting library is; nothing of it is
# committed).
set(HELIFLEX_DIS_JS ${CMAKE_BINARY_DIR}/dis_js)
add_custom_command(
  OUTPUT ${HELIFLEX_DIS_JS}/node_modules/open-dis/package.json ${HELIFLEX_DIS_JS}/decode.js
  COMMAND ${CMAKE_COMMAND} -E make_directory ${HELIFLEX_DIS_JS}
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/integration/dis-js/package.json
          ${CMAKE_CURRENT_SOURCE_DIR}/integration/dis-js/package-lock.json
          ${CMAKE_CURRENT_SOURCE_DIR}/integration/dis-js/decode.js ${HELIFLEX_DIS_JS}
  COMMAND ${HELIFLEX_NPM} ci --no-audit --no-fund --ignore-scripts --fetch-timeout=60000
          --fetch-retries=2 --loglevel=error
  COMMAND ${CMAKE_COMMAND} -E touch ${HELIFLEX_DIS_JS}/node_modules/open-dis/package.json
  WORKING_DIRECTORY ${HELIFLEX_DIS_JS}
  DEPENDS integration/dis-js/package.json integration/dis-js/package-lock.json
          integration/dis-js/decode.js
  COMMENT "npm ci: the DIS decoder of the bridge tests (open-dis)"
  VERBATIM)
add_custom_target(heliflex_dis_js DEPENDS ${HELIFLEX_DIS_JS}/node_modules/open-dis/package.json)
heliflex_process_tests(bridge_tests integration/bridge_test.cpp)
target_link_libraries(bridge_tests PRIVATE heliflex_bridge_codec)
target_compile_definitions(bridge_tests PRIVATE HELIFLEX_DIS_JS_DIR="${HELIFLEX_DIS_JS}")
add_dependencies(bridge_tests heliflex_dis_js)
gtest_discover_tests(bridge_tests PROPERTIES ENVIRONMENT HELIFLEX_PLACEMENT=off LABELS integration TIMEOUT 240)

# The real FlightGear with heliflex-bridge (label visual): skipped where fgfs is not installed
# (HELIFLEX_WITH_FLIGHTGEAR=1 deploy/setup.sh installs it; .ci/run does). Serial: FlightGear
# renders in software and takes both cores while it loads.
heliflex_process_tests(visual_tests integration/flightgear_test.cpp)
target_link_libraries(visual_tests PRIVATE heliflex_bridge_codec PkgConfig::HTTPLIB)
gtest_discover_tests(visual_tests PROPERTIES ENVIRONMENT HELIFLEX_PLACEMENT=off LABELS visual TIMEOUT 280 RUN_SERIAL ON)

# heliflex-view: live view and replay, the page read back from headless Chromium.
heliflex_process_tests(view_tests integration/view_test.cpp)
target_link_libraries(view_tests PRIVATE PkgConfig::HTTPLIB)
gtest_discover_tests(view_tests PROPERTIES ENVIRONMENT HELIFLEX_PLACEMENT=off LABELS integration TIMEOUT 120)
endif()

# Every test's processes run unplaced and at normal priority (HELIFLEX_PLACEMENT=off, deploy/
# README.md "Placement and priority"): two tests at once would otherwise put both runs' critical
# paths on the same CPU. deploy.run_sh tests the defaults.
get_property(heliflex_added_tests DIRECTORY PROPERTY TESTS)
if(heliflex_added_tests)
  set_property(TEST ${heliflex_added_tests} APPEND PROPERTY ENVIRONMENT HELIFLEX_PLACEMENT=off)
endif()
