# The Qt Widgets application library over core: the document, the window and the viewport.
add_library(posemls_ui STATIC
  background_task.cpp
  camera.cpp
  clip_editor.cpp
  document.cpp
  export_dialog.cpp
  main_window.cpp
  mesh_renderer.cpp
  offscreen_renderer.cpp
  playback_controller.cpp
  recovery.cpp
  screenshot.cpp
  shortcuts_dialog.cpp
  timeline_clip_command.cpp
  timeline_dock.cpp
  timeline_keying.cpp
  timeline_widget.cpp
  viewport.cpp
)
add_library(posemls::ui ALIAS posemls_ui)
target_include_directories(posemls_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(posemls_ui
  PUBLIC posemls::core Qt6::Widgets Qt6::OpenGLWidgets Qt6::OpenGL
  PRIVATE nlohmann_json::nlohmann_json posemls_warnings posemls_optimise posemls_sanitize)
target_compile_definitions(posemls_ui PUBLIC POSEMLS_VERSION="${PROJECT_VERSION}"
  POSEMLS_EXAMPLE_PROJECT="${PROJECT_SOURCE_DIR}/examples/01_figure_wave/figure_wave.posemls")
