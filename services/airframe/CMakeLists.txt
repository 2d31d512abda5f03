add_library(heliflex_airframe_model model/airframe.cpp model/aircraft_file.cpp model/airframe_role.cpp)
target_include_directories(heliflex_airframe_model PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/model> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(heliflex_airframe_model PROPERTIES EXPORT_NAME airframe_model)
target_link_libraries(heliflex_airframe_model PUBLIC heliflex_core Eigen3::Eigen)
target_compile_options(heliflex_airframe_model PRIVATE ${HELIFLEX_WARNINGS})

add_executable(heliflex-airframe main.cpp)
target_link_libraries(heliflex-airframe PRIVATE heliflex_shell heliflex_airframe_model)
target_compile_options(heliflex-airframe PRIVATE ${HELIFLEX_WARNINGS})
