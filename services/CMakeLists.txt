add_subdirectory(rotor)
add_subdirectory(airframe)

# heliflex_models: the model of each role for a scenario (models.hpp) and the in-process
# harness; links every model library.
add_library(heliflex_models models/models.cpp models/harness.cpp models/trim.cpp models/trim_report.cpp models/flight_modes.cpp models/pilot_controls.cpp models/config_check.cpp models/two_mass.cpp models/run_checkpoint.cpp)
target_link_libraries(heliflex_models PUBLIC heliflex_core heliflex_rotor_model heliflex_airframe_model)
target_include_directories(heliflex_models PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/models> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(heliflex_models PROPERTIES EXPORT_NAME models)
target_compile_options(heliflex_models PRIVATE ${HELIFLEX_WARNINGS})
# heliflex_shell: the DDS shells that run the models (the role service of rotor, airframe and
# controls, and the conversions between the model structs and the IDL types).
add_library(heliflex_shell shell/trim_convert.cpp shell/role_service.cpp shell/role_loop.cpp
  shell/role_steps.cpp shell/role_trim.cpp shell/role_checkpoint.cpp shell/role_models.cpp)
target_include_directories(heliflex_shell PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/shell)
target_link_libraries(heliflex_shell PUBLIC heliflex_dds heliflex_models)
target_compile_options(heliflex_shell PRIVATE ${HELIFLEX_WARNINGS})
# The supervisor's and the monitor's logic, as libraries their programs (and tests) call. The
# monitor, like every observer (view, bridge), links the DDS plumbing and the message types only:
# no model library (tests/structure/observers_link_no_model_test.sh).
foreach(lib supervisor monitor)
  add_library(heliflex_${lib} ${lib}/${lib}.cpp)
  target_include_directories(heliflex_${lib} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/${lib})
  target_compile_options(heliflex_${lib} PRIVATE ${HELIFLEX_WARNINGS})
endforeach()
target_link_libraries(heliflex_supervisor PUBLIC heliflex_shell)
target_link_libraries(heliflex_monitor PUBLIC heliflex_dds)
foreach(svc supervisor controls monitor)
  add_executable(heliflex-${svc} ${svc}/main.cpp)
  target_compile_options(heliflex-${svc} PRIVATE ${HELIFLEX_WARNINGS})
endforeach()
target_link_libraries(heliflex-supervisor PRIVATE heliflex_supervisor heliflex_shell)
target_link_libraries(heliflex-controls PRIVATE heliflex_shell)
target_link_libraries(heliflex-monitor PRIVATE heliflex_monitor)
# heliflex-relay: a run's per-step topics again on another domain, for outside readers at the
# cost of one (an observer: the DDS plumbing and the message types only).
add_executable(heliflex-relay relay/main.cpp)
target_link_libraries(heliflex-relay PRIVATE heliflex_dds)
target_compile_options(heliflex-relay PRIVATE ${HELIFLEX_WARNINGS})
add_executable(heliflex-sim sim/main.cpp)
target_link_libraries(heliflex-sim PRIVATE heliflex_models CLI11::CLI11)
target_compile_options(heliflex-sim PRIVATE ${HELIFLEX_WARNINGS})
add_executable(heliflex-report report/main.cpp)
target_link_libraries(heliflex-report PRIVATE heliflex_core CLI11::CLI11)
target_compile_options(heliflex-report PRIVATE ${HELIFLEX_WARNINGS})

# heliflex-stick: a pilot on the domain (PilotInput from a joystick through SDL2, or a script).
find_package(SDL2 REQUIRED)
add_library(heliflex_stick stick/stick.cpp stick/stick_device.cpp)
target_link_libraries(heliflex_stick PUBLIC heliflex_models SDL2::SDL2)
target_include_directories(heliflex_stick PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/stick)
target_compile_options(heliflex_stick PRIVATE ${HELIFLEX_WARNINGS})
add_executable(heliflex-stick stick/main.cpp)
target_link_libraries(heliflex-stick PRIVATE heliflex_stick heliflex_dds)
target_compile_options(heliflex-stick PRIVATE ${HELIFLEX_WARNINGS})

# heliflex-view: the live view (cpp-httplib, Debian libcpp-httplib-dev, through pkg-config). Its
# page's plotting library, uPlot, comes from the npm registry at build time (view/web's
# package.json and package-lock.json, `npm ci`); nothing of it is committed. The page and the
# library are compiled in (cmake/embed_view_page.cmake writes them into view_page.cpp).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)
# Without npm (a first `deploy/run.sh`, which needs no view: deploy/setup.sh run) heliflex-view is
# left out; the tests need it.
find_program(HELIFLEX_NPM npm)
if(NOT HELIFLEX_NPM AND (HELIFLEX_BUILD_TESTS OR HELIFLEX_BUILD_BENCHMARKS))
  message(FATAL_ERROR "npm not found: heliflex-view fetches its plotting library (uplot) from "
                      "the npm registry at build time, and the tests and benchmarks need it "
                      "(deploy/setup.sh installs npm)")
elseif(NOT HELIFLEX_NPM)
  message(WARNING "npm not found: heliflex-view is not built (it fetches its plotting library "
                  "from the npm registry at build time; deploy/setup.sh installs npm)")
else()
set(HELIFLEX_VIEW_WEB ${CMAKE_BINARY_DIR}/view_web)
set(HELIFLEX_UPLOT ${HELIFLEX_VIEW_WEB}/node_modules/uplot/dist)
set(HELIFLEX_UPLOT_LICENSE ${HELIFLEX_VIEW_WEB}/node_modules/uplot/LICENSE)
add_custom_command(
  OUTPUT ${HELIFLEX_UPLOT}/uPlot.iife.min.js ${HELIFLEX_UPLOT}/uPlot.min.css ${HELIFLEX_UPLOT_LICENSE}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${HELIFLEX_VIEW_WEB}
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/view/web/package.json
          ${CMAKE_CURRENT_SOURCE_DIR}/view/web/package-lock.json ${HELIFLEX_VIEW_WEB}
  COMMAND ${HELIFLEX_NPM} ci --no-audit --no-fund --ignore-scripts --fetch-timeout=60000
          --fetch-retries=2 --loglevel=error
  COMMAND ${CMAKE_COMMAND} -E touch ${HELIFLEX_UPLOT}/uPlot.iife.min.js ${HELIFLEX_UPLOT}/uPlot.min.css
          ${HELIFLEX_UPLOT_LICENSE}
  WORKING_DIRECTORY ${HELIFLEX_VIEW_WEB}
  DEPENDS view/web/package.json view/web/package-lock.json
  COMMENT "npm ci: the view page's plotting library (uplot) from the npm registry"
  VERBATIM)
add_custom_command(
  OUTPUT ${CMAKE_BINARY_DIR}/generated/view_page.cpp
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_BINARY_DIR}/generated/view_page.cpp
          -DPAGE=${CMAKE_CURRENT_SOURCE_DIR}/view/page.html -DJS=${HELIFLEX_UPLOT}/uPlot.iife.min.js
          -DCSS=${HELIFLEX_UPLOT}/uPlot.min.css
          -DLICENSE=${HELIFLEX_UPLOT_LICENSE} -P ${PROJECT_SOURCE_DIR}/cmake/embed_view_page.cmake
  DEPENDS view/page.html ${HELIFLEX_UPLOT}/uPlot.iife.min.js ${HELIFLEX_UPLOT}/uPlot.min.css
          ${HELIFLEX_UPLOT_LICENSE}
          ${PROJECT_SOURCE_DIR}/cmake/embed_view_page.cmake
  COMMENT "heliflex-view: page and plotting library compiled in"
  VERBATIM)
add_library(heliflex_view view/view.cpp ${CMAKE_BINARY_DIR}/generated/view_page.cpp)
target_include_directories(heliflex_view PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/view)
target_link_libraries(heliflex_view PUBLIC heliflex_dds PRIVATE PkgConfig::HTTPLIB)
target_compile_options(heliflex_view PRIVATE ${HELIFLEX_WARNINGS})
add_executable(heliflex-view view/main.cpp)
target_link_libraries(heliflex-view PRIVATE heliflex_view)
target_compile_options(heliflex-view PRIVATE ${HELIFLEX_WARNINGS})
endif()

# heliflex-bridge: the aircraft to FlightGear (native FDM) and DIS, an observer. Its pure parts
# (geodesy, the packet encodings, dead reckoning) are heliflex_bridge_codec, which links only the
# core (Eigen): the unit tests and an embedding program use them without DDS.
add_library(heliflex_bridge_codec bridge/geodesy.cpp bridge/fg_net_fdm.cpp bridge/dis.cpp)
target_include_directories(heliflex_bridge_codec PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/bridge)
target_link_libraries(heliflex_bridge_codec PUBLIC Eigen3::Eigen)
target_compile_options(heliflex_bridge_codec PRIVATE ${HELIFLEX_WARNINGS})
add_library(heliflex_bridge bridge/bridge.cpp)
target_link_libraries(heliflex_bridge PUBLIC heliflex_bridge_codec heliflex_dds)
target_compile_options(heliflex_bridge PRIVATE ${HELIFLEX_WARNINGS})
add_executable(heliflex-bridge bridge/main.cpp)
target_link_libraries(heliflex-bridge PRIVATE heliflex_bridge)
target_compile_options(heliflex-bridge PRIVATE ${HELIFLEX_WARNINGS})
