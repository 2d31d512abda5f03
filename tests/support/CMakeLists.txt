# heliflex_testing (heliflex::testing once installed): the run fixture for multi-process tests of
# your own (heliflex/testing/run.hpp) and the process handling heliflex's tests use. It needs no
# DDS and no test framework.
add_library(heliflex_testing run.cpp)
target_include_directories(heliflex_testing PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(heliflex_testing PUBLIC heliflex_core nlohmann_json::nlohmann_json)
target_compile_options(heliflex_testing PRIVATE ${HELIFLEX_WARNINGS})
set_target_properties(heliflex_testing PROPERTIES EXPORT_NAME testing)

# heliflex-probe: a participant for tests: joins a domain, reads or injects samples, checks
# security (the security and input-rejection tests; installed for your own).
add_executable(heliflex-probe probe_main.cpp)
target_link_libraries(heliflex-probe PRIVATE heliflex_shell nlohmann_json::nlohmann_json)
target_compile_options(heliflex-probe PRIVATE ${HELIFLEX_WARNINGS})
