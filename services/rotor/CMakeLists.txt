# heliflex_rotor_model: the rotor model library (pure, no DDS).
add_library(heliflex_rotor_model model/blade.cpp model/assumed_modes.cpp model/modal_analysis.cpp
  model/finite_difference.cpp model/modal_response.cpp model/frames.cpp model/kinematics.cpp
  model/airfoil_table.cpp model/loads.cpp model/multiblade.cpp model/elastic_rotor.cpp
  model/blade_element.cpp model/uniform_inflow.cpp model/rotor_role.cpp model/leishman_beddoes.cpp model/peters_he.cpp model/wake_curvature.cpp
  model/section.cpp)
target_include_directories(heliflex_rotor_model PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/model> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(heliflex_rotor_model PROPERTIES EXPORT_NAME rotor_model)
target_link_libraries(heliflex_rotor_model PUBLIC heliflex_core Eigen3::Eigen)
target_compile_options(heliflex_rotor_model PRIVATE ${HELIFLEX_WARNINGS})

add_executable(heliflex-rotor main.cpp)
target_link_libraries(heliflex-rotor PRIVATE heliflex_shell heliflex_rotor_model)
target_compile_options(heliflex-rotor PRIVATE ${HELIFLEX_WARNINGS})

add_executable(heliflex-modes modes_main.cpp)
target_link_libraries(heliflex-modes PRIVATE heliflex_models CLI11::CLI11)
target_compile_options(heliflex-modes PRIVATE ${HELIFLEX_WARNINGS})

# heliflex-section: one aerofoil section in prescribed motion (Leishman-Beddoes or the table).
add_executable(heliflex-section section_main.cpp)
target_link_libraries(heliflex-section PRIVATE heliflex_rotor_model CLI11::CLI11)
target_compile_options(heliflex-section PRIVATE ${HELIFLEX_WARNINGS})
