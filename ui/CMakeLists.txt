# The Qt Widgets application library over core: the document, the window and the viewport.
add_library(posemls_ui STATIC
  actions/export_actions.cpp
  actions/ik_actions.cpp
  actions/onion_skin_actions.cpp
  actions/pose_actions.cpp
  actions/mesh_frame_actions.cpp
  actions/motion_actions.cpp
  actions/project_actions.cpp
  actions/recent_files.cpp
  actions/rig_actions.cpp
  common/arrow_keys.cpp
  common/background_task.cpp
  common/progress_wait.cpp
  dialogs/export_dialog.cpp
  dialogs/mesh_relink.cpp
  dialogs/mesh_report_dialog.cpp
  dialogs/motion_mapping_dialog.cpp
  dialogs/recovery.cpp
  dialogs/shortcuts_dialog.cpp
  docks/fit_report_dock.cpp
  docks/outliner_dock.cpp
  docks/properties_dock.cpp
  document/disk_watch.cpp
  docks/undo_history_dock.cpp
  document/document.cpp
  document/display_state.cpp
  document/document_edit.cpp
  document/display_proxy.cpp
  document/scene_loading.cpp
  document/document_ik.cpp
  document/weights_job.cpp
  document/weights_service.cpp
  timeline/animation_controller.cpp
  timeline/clip_editor.cpp
  timeline/graph_editor_curves.cpp
  timeline/graph_editor_dock.cpp
  timeline/graph_editor_view.cpp
  timeline/graph_editor_widget.cpp
  timeline/graph_editor_widget_paint.cpp
  timeline/playback_controller.cpp
  timeline/timeline_dock.cpp
  timeline/timeline_layout.cpp
  timeline/timeline_widget.cpp
  timeline/timeline_widget_input.cpp
  timeline/timeline_widget_paint.cpp
  tools/ik_controls.cpp
  tools/limb_probe.cpp
  tools/pose_tool.cpp
  tools/marker_tool.cpp
  tools/rig_tool.cpp
  tools/transform_math.cpp
  tools/transform_session.cpp
  viewport/camera.cpp
  viewport/gizmo.cpp
  viewport/gl_capabilities.cpp
  viewport/gl_program.cpp
  viewport/handle_geometry.cpp
  viewport/handle_renderer.cpp
  viewport/mesh_renderer.cpp
  viewport/offscreen_renderer.cpp
  viewport/overlay_scene.cpp
  viewport/picking.cpp
  viewport/screenshot.cpp
  viewport/view_ray.cpp
  viewport/viewport.cpp
  viewport/viewport_onion_skin.cpp
  viewport/onion_skin.cpp
  viewport/ghost_renderer.cpp
  window/disk_change_prompt.cpp
  window/antialiasing_menu.cpp
  window/main_window.cpp
  window/proxy_menu.cpp
  window/session_recovery.cpp
  window/viewport_key_router.cpp
  window/weights_status.cpp
)
add_library(posemls::ui ALIAS posemls_ui)
target_include_directories(posemls_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(posemls_ui
  PUBLIC posemls::core Qt6::Widgets Qt6::OpenGLWidgets Qt6::OpenGL
  PRIVATE nlohmann_json::nlohmann_json posemls_warnings posemls_optimise posemls_sanitize)
target_compile_definitions(posemls_ui PUBLIC POSEMLS_VERSION="${PROJECT_VERSION}"
  POSEMLS_EXAMPLE_PROJECT="${PROJECT_SOURCE_DIR}/examples/01_figure_wave/figure_wave.posemls"
  POSEMLS_RIGS_DIR="${PROJECT_SOURCE_DIR}/rigs")
posemls_precompile_headers(posemls_ui QT)
