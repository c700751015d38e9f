# The Qt Widgets application library over core: the document, the window and the viewport.
add_library(posemls_ui STATIC
  animation_controller.cpp
  background_task.cpp
  camera.cpp
  clip_editor.cpp
  commands/clip_command.cpp
  commands/options_command.cpp
  commands/pose_command.cpp
  commands/rig_command.cpp
  document.cpp
  document_edit.cpp
  export_dialog.cpp
  gizmo.cpp
  gl_program.cpp
  handle_geometry.cpp
  handle_renderer.cpp
  limb_probe.cpp
  main_window.cpp
  mesh_relink.cpp
  mesh_renderer.cpp
  offscreen_renderer.cpp
  outliner_dock.cpp
  overlay_scene.cpp
  picking.cpp
  playback_controller.cpp
  pose_actions.cpp
  pose_tool.cpp
  project_actions.cpp
  properties_dock.cpp
  rig_actions.cpp
  rig_tool.cpp
  recent_files.cpp
  recovery.cpp
  screenshot.cpp
  shortcuts_dialog.cpp
  timeline_clip_command.cpp
  timeline_dock.cpp
  timeline_keying.cpp
  timeline_widget.cpp
  transform_math.cpp
  transform_session.cpp
  view_ray.cpp
  viewport.cpp
  weights_job.cpp
  weights_status.cpp
)
add_library(posemls::ui ALIAS posemls_ui)
target_include_directories(posemls_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(posemls_ui
  PUBLIC posemls::core Qt6::Widgets Qt6::OpenGLWidgets Qt6::OpenGL
  PRIVATE nlohmann_json::nlohmann_json posemls_warnings posemls_optimise posemls_sanitize)
target_compile_definitions(posemls_ui PUBLIC POSEMLS_VERSION="${PROJECT_VERSION}"
  POSEMLS_EXAMPLE_PROJECT="${PROJECT_SOURCE_DIR}/examples/01_figure_wave/figure_wave.posemls"
  POSEMLS_RIGS_DIR="${PROJECT_SOURCE_DIR}/rigs")
