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

# Every GUI test is its own ctest entry, found in the executable (gtest_discover_tests, as
# core and the CLI do), so a new suite runs without being listed here. Qt's offscreen
# platform gets OpenGL through GLX, so the tests need an X display: one Xvfb server for the
# whole run (the ctest fixture gui.xvfb), whose display each test reads through
# with_display.sh. Each test process keeps its own settings, data and scratch folders, so
# tests run side by side.
find_program(POSEMLS_XVFB Xvfb)
set(gui_display_file ${CMAKE_CURRENT_BINARY_DIR}/xvfb-display)
if(POSEMLS_XVFB)
  add_test(NAME gui.xvfb.start COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/xvfb.sh start ${gui_display_file})
  add_test(NAME gui.xvfb.stop COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/xvfb.sh stop ${gui_display_file})
  set_tests_properties(gui.xvfb.start PROPERTIES FIXTURES_SETUP xvfb LABELS gui)
  set_tests_properties(gui.xvfb.stop PROPERTIES FIXTURES_CLEANUP xvfb LABELS gui)
  set(gui_fixture FIXTURES_REQUIRED xvfb)
else()
  message(STATUS "Xvfb not found: the GUI tests that draw need an X display")
endif()
set_target_properties(posemls_gui_tests PROPERTIES
  CROSSCOMPILING_EMULATOR "${CMAKE_CURRENT_SOURCE_DIR}/with_display.sh;${gui_display_file}")

# Every test on the offscreen platform (where the viewport draws through its offscreen
# fallback) ...
gtest_discover_tests(posemls_gui_tests TEST_PREFIX gui. DISCOVERY_TIMEOUT 120
  PROPERTIES ENVIRONMENT QT_QPA_PLATFORM=offscreen LABELS gui ${gui_fixture})
# ... and the window's and viewport's again on X (xcb), where the viewport is a QOpenGLWidget; one at
# a time (xcb_focus): windows on one display take each other's focus.
if(POSEMLS_XVFB)
  gtest_discover_tests(posemls_gui_tests TEST_PREFIX gui.xcb. DISCOVERY_TIMEOUT 120
    TEST_FILTER "MainWindow.*:ViewportTest.*:Posing.*:IkPosing.*:RigBuilding.*:RealMeshes.*:CharacterFrame.*:Animate.*:ResponsiveWork.*:RoughEdges.*:FirstUse.*:OnionSkin.*:PosedSurfaces.*:RiggedImport.*:HostileFiles.*"
    PROPERTIES ENVIRONMENT QT_QPA_PLATFORM=xcb LABELS gui RESOURCE_LOCK xcb_focus ${gui_fixture})
endif()
