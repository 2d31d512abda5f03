# cmake --install: the programs, the shared libraries, the model headers, the IDL and the data
# (profiles, scenarios, aircraft, aerofoils, stick mappings) in the usual places; and
# find_package(heliflex) for an outside project: heliflex::core, ::rotor_model,
# ::airframe_model, ::models (the model libraries) and ::testing (the run fixture).
include(CMakePackageConfigHelpers)

install(TARGETS heliflex-supervisor heliflex-rotor heliflex-airframe heliflex-controls
                heliflex-monitor heliflex-sim heliflex-report heliflex-modes heliflex-section heliflex-stick
                heliflex-probe heliflex-bridge heliflex-relay
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The DDS shells' libraries: needed by the programs, not exported (an outside project that
# speaks DDS uses the IDL, idl/README.md).
install(TARGETS heliflex_dds heliflex_shell heliflex_stick heliflex_supervisor heliflex_monitor
                heliflex_bridge heliflex_bridge_codec
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
if(TARGET heliflex-view)  # not built without npm (services/CMakeLists.txt)
  install(TARGETS heliflex-view RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(TARGETS heliflex_view LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
endif()
install(TARGETS heliflex_core heliflex_rotor_model heliflex_airframe_model heliflex_models
                heliflex_testing
        EXPORT heliflexTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
foreach(dir common services/rotor/model services/airframe/model services/models tests/support)
  install(DIRECTORY ${CMAKE_SOURCE_DIR}/${dir}/heliflex DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
          FILES_MATCHING PATTERN "*.hpp")
endforeach()

set(HELIFLEX_DATA ${CMAKE_INSTALL_DATADIR}/heliflex)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/deploy/aircraft ${CMAKE_SOURCE_DIR}/deploy/airfoils
                  ${CMAKE_SOURCE_DIR}/deploy/profiles ${CMAKE_SOURCE_DIR}/deploy/scenarios
                  ${CMAKE_SOURCE_DIR}/deploy/sticks
        DESTINATION ${HELIFLEX_DATA})
install(FILES ${CMAKE_SOURCE_DIR}/idl/heliflex.idl ${CMAKE_SOURCE_DIR}/idl/README.md
        DESTINATION ${HELIFLEX_DATA}/idl)
install(FILES ${CMAKE_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES ${CMAKE_SOURCE_DIR}/deploy/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR}
        RENAME running.md)
install(FILES ${CMAKE_SOURCE_DIR}/docs/DESIGN.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

set(HELIFLEX_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/heliflex)
install(EXPORT heliflexTargets NAMESPACE heliflex:: DESTINATION ${HELIFLEX_CMAKE_DIR})
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/heliflexConfig.cmake.in
  ${CMAKE_BINARY_DIR}/heliflexConfig.cmake INSTALL_DESTINATION ${HELIFLEX_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/heliflexConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/heliflexConfig.cmake
              ${CMAKE_BINARY_DIR}/heliflexConfigVersion.cmake
        DESTINATION ${HELIFLEX_CMAKE_DIR})
