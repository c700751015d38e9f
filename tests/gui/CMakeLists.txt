# GUI tests: the camera maths, the document, the window, the viewport's mouse handling,
# headless screenshots (in-process and through the posemls executable), the gizmo and
# picking maths, and posing, rig building and project files through the real widgets.
# tests/gui/<area>/ mirrors ui/<area>/; the shared fixtures stay at the top.
file(GLOB_RECURSE gui_test_sources CONFIGURE_DEPENDS *.cpp)
add_executable(posemls_gui_tests ${gui_test_sources})
# posemls_optimise too: the tests share Eigen types with posemls_ui, so they must agree on
# -march (fixed-size Eigen types are aligned differently with AVX-512).
target_link_libraries(posemls_gui_tests PRIVATE posemls::ui Qt6::Test GTest::gtest posemls_test_paths TinyGLTF::TinyGLTF
  posemls_warnings posemls_optimise posemls_sanitize)
target_include_directories(posemls_gui_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(posemls_gui_tests PRIVATE POSEMLS_GUI_APP="$<TARGET_FILE:posemls>")
add_dependencies(posemls_gui_tests posemls posemls-cli)
posemls_precompile_headers(posemls_gui_tests GTEST QT)

# Qt's offscreen platform gets OpenGL through GLX, so it needs an X display too: the tests
# run under xvfb-run when it is installed, one at a time (RESOURCE_LOCK) as xvfb-run -a
# can race for a display number.
find_program(POSEMLS_XVFB_RUN xvfb-run)
if(POSEMLS_XVFB_RUN)
  set(gui_test_launcher ${POSEMLS_XVFB_RUN} -a -s "-screen 0 1280x1024x24")
else()
  message(STATUS "xvfb-run not found: the GUI tests that draw need an X display")
endif()

# The OpenGL driver and D-Bus leak at exit, from libraries unloaded before LeakSanitizer
# reports, so leaks are not checked in the GUI tests (ASan's other checks still run).
set(gui_test_sanitizer_options "ASAN_OPTIONS=detect_leaks=0")

# One ctest entry per suite on the offscreen platform (where the viewport draws through
# its offscreen fallback) ...
foreach(suite Camera Document MainWindow RealMeshes DiskChanges ViewportTest Screenshot Gizmo DocumentEdit Posing IkPosing RigBuilding ProjectFiles Timeline DockedTimeline Playback ExportDialog ExportDialogSkin Recovery Shortcuts AnimationController Animate AnimateRecovery AnimateMissingMesh DisplayProxyTest ResponsiveWork GlCapabilities RoughEdges GraphCurves GraphEditor GraphEditorWindow OnionSkin OnionSkinFrames)
  add_test(NAME gui.${suite}
    COMMAND ${gui_test_launcher} $<TARGET_FILE:posemls_gui_tests> --gtest_filter=${suite}.*)
  set_tests_properties(gui.${suite} PROPERTIES
    ENVIRONMENT "QT_QPA_PLATFORM=offscreen;${gui_test_sanitizer_options}" LABELS gui RESOURCE_LOCK xvfb)
endforeach()
# ... and the window and viewport again on X (xcb), where the viewport is a QOpenGLWidget.
if(POSEMLS_XVFB_RUN)
  foreach(suite MainWindow ViewportTest Posing IkPosing RigBuilding RealMeshes Animate ResponsiveWork RoughEdges)
    add_test(NAME gui.xcb.${suite}
      COMMAND ${gui_test_launcher} $<TARGET_FILE:posemls_gui_tests> --gtest_filter=${suite}.*)
    set_tests_properties(gui.xcb.${suite} PROPERTIES
      ENVIRONMENT "QT_QPA_PLATFORM=xcb;${gui_test_sanitizer_options}" LABELS gui RESOURCE_LOCK xvfb)
  endforeach()
endif()
