# Thin entry points: the command-line tool and the GUI.
add_executable(posemls-cli
  cli/main.cpp
  cli/cli_args.cpp
  cli/cli_checks.cpp
  cli/cmd_info.cpp
  cli/cmd_figure.cpp
  cli/cmd_deform.cpp
  cli/cmd_rigidity.cpp
  cli/deform_options.cpp
  cli/cmd_fit_rig.cpp
  cli/cmd_project.cpp
  cli/cmd_export.cpp
  cli/cmd_import_motion.cpp
)
target_include_directories(posemls-cli PRIVATE cli)
target_link_libraries(posemls-cli PRIVATE posemls::core nlohmann_json::nlohmann_json posemls_warnings posemls_optimise posemls_sanitize)

if(POSEMLS_BUILD_GUI)
  qt_add_executable(posemls gui/main.cpp)
  target_link_libraries(posemls PRIVATE posemls::ui posemls_warnings posemls_optimise posemls_sanitize)
endif()
