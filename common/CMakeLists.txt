# heliflex_core: what every part shares, without DDS and without models: configuration files,
# the message structs, the role interfaces the models implement (roles.hpp), recording, reports. The models, the
# in-process harness and the DDS shells that run models are in services/.
add_library(heliflex_core
  yaml_fields.cpp errors.cpp scenario.cpp control_schedule.cpp recorder.cpp recorder_hdf5.cpp
  report.cpp state_archive.cpp checkpoint.cpp messages.cpp control_travel.cpp
  atmosphere.cpp build_id.cpp schema.cpp config_schemas.cpp
  data_dir.cpp shm_files.cpp gnuplot.cpp)
target_include_directories(heliflex_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(heliflex_core PRIVATE ${CMAKE_BINARY_DIR}/generated/build_id)
add_dependencies(heliflex_core heliflex_build_id)
# HDF5 (Debian libhdf5-dev, found by pkg-config: CMake's FindHDF5 needs the C language) for the
# recorder's HDF5 format: a private dependency, by its library paths, so that an installed
# heliflex needs no HDF5 CMake package.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HELIFLEX_HDF5 REQUIRED hdf5)
target_include_directories(heliflex_core PRIVATE ${HELIFLEX_HDF5_INCLUDE_DIRS})
target_link_libraries(heliflex_core PUBLIC yaml-cpp spdlog::spdlog nlohmann_json::nlohmann_json Eigen3::Eigen
  PRIVATE ${CMAKE_DL_LIBS} ${HELIFLEX_HDF5_LINK_LIBRARIES})
set_target_properties(heliflex_core PROPERTIES EXPORT_NAME core)
target_compile_options(heliflex_core PRIVATE ${HELIFLEX_WARNINGS})

# heliflex_dds: participant, QoS, typed endpoints, status and peers (no model: the service
# shells that run models are heliflex_shell in services/).
add_library(heliflex_dds dds/node.cpp dds/convert.cpp dds/service_base.cpp dds/placement.cpp
  dds/thread_kinds.cpp
  dds/min_separation_filter.cpp)
target_include_directories(heliflex_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/dds)
# OpenSSL (libssl-dev, already a dependency of Fast DDS security): certificates are checked
# before Fast DDS sees them, so that a refusal names the file and the reason.
find_package(OpenSSL REQUIRED)
target_link_libraries(heliflex_dds PUBLIC heliflex_core heliflex_idl CLI11::CLI11 PRIVATE OpenSSL::Crypto)
target_compile_options(heliflex_dds PRIVATE ${HELIFLEX_WARNINGS})
# Every program and library that uses heliflex_dds has it as a direct dependency, ahead of the C
# library in the symbol search: its pthread_create (dds/thread_kinds.cpp) must be the one Fast
# DDS's threads are started with. The toolchain links --as-needed by default, which would drop
# it from a program that calls nothing of it directly (heliflex-rotor reaches it through
# heliflex_shell, where libc comes first).
target_link_options(heliflex_dds INTERFACE "LINKER:--no-as-needed")
target_link_libraries(heliflex_dds PRIVATE dl)
