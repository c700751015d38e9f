# The performance benchmark: a harness that prints a table (and --json). Built by
# default; not part of the timed test run, except a --quick smoke run that asserts no time.
add_executable(posemls_bench
  bench_main.cpp
  bench_cases.cpp
  baselines.cpp
  timing.cpp
)
target_include_directories(posemls_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(posemls_bench PRIVATE posemls::core posemls_test_paths nlohmann_json::nlohmann_json
  posemls_warnings posemls_optimise)
add_test(NAME bench.quick_smoke COMMAND posemls_bench --quick --repeats 3)
set_tests_properties(bench.quick_smoke PROPERTIES LABELS bench TIMEOUT 600)

# Bake + glTF export of the reference character, per target encoding.
add_executable(posemls_bench_export export_bench.cpp timing.cpp)
target_include_directories(posemls_bench_export PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(posemls_bench_export PRIVATE posemls::core posemls_test_paths posemls_warnings posemls_optimise)
add_test(NAME bench.export_quick_smoke COMMAND posemls_bench_export --quick --out ${CMAKE_CURRENT_BINARY_DIR}/export-smoke)
set_tests_properties(bench.export_quick_smoke PROPERTIES LABELS bench TIMEOUT 600)

# Opening (up axis, orientation) at a million triangles and fit-rig at 100k vertices.
add_executable(posemls_bench_open_fit open_fit_bench.cpp timing.cpp)
target_include_directories(posemls_bench_open_fit PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(posemls_bench_open_fit PRIVATE posemls::core posemls_test_paths posemls_warnings posemls_optimise)
add_test(NAME bench.open_fit_quick_smoke COMMAND posemls_bench_open_fit --quick)
set_tests_properties(bench.open_fit_quick_smoke PROPERTIES LABELS bench TIMEOUT 600)
# Topological weights on point clouds: the k-d tree neighbour graph (1M points; 10M with --huge).
add_executable(posemls_bench_cloud cloud_bench.cpp timing.cpp)
target_include_directories(posemls_bench_cloud PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/core/src)
target_link_libraries(posemls_bench_cloud PRIVATE posemls::core posemls_warnings posemls_optimise)
add_test(NAME bench.cloud_quick_smoke COMMAND posemls_bench_cloud --quick)
set_tests_properties(bench.cloud_quick_smoke PROPERTIES LABELS bench TIMEOUT 600)
# Deformation quality: the rigidity report of the standard poses per setting (issue 16).
add_executable(posemls_bench_quality quality_main.cpp standard_poses.cpp flip_analysis.cpp timing.cpp blender_anchor.cpp
                                     blender_comparison.cpp)
target_include_directories(posemls_bench_quality PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(posemls_bench_quality PRIVATE posemls::core posemls_test_paths posemls_warnings posemls_optimise)
add_test(NAME bench.quality_quick_smoke COMMAND posemls_bench_quality --quick --flips "default: surface a4 b1 fw4")
set_tests_properties(bench.quality_quick_smoke PROPERTIES LABELS bench TIMEOUT 600)

# The GUI's pose-update pipeline (document, viewport, display proxy) at up to 3M vertices.
if(TARGET posemls_ui)
  add_executable(posemls_bench_pipeline pipeline_bench.cpp pipeline_scene.cpp)
  target_link_libraries(posemls_bench_pipeline PRIVATE posemls::ui posemls_test_paths posemls_warnings posemls_optimise)
  find_program(POSEMLS_XVFB_RUN xvfb-run)
  if(POSEMLS_XVFB_RUN)
    add_test(NAME bench.pipeline_quick_smoke
      COMMAND ${POSEMLS_XVFB_RUN} -a -s "-screen 0 1280x1024x24" $<TARGET_FILE:posemls_bench_pipeline> --quick)
    set_tests_properties(bench.pipeline_quick_smoke PROPERTIES LABELS bench TIMEOUT 600
      ENVIRONMENT "QT_QPA_PLATFORM=offscreen" RESOURCE_LOCK xvfb)
  endif()
  # Latency from real X input (XTEST) to the frame on screen, in the real window.
  find_package(X11 COMPONENTS Xtst)
  if(X11_FOUND AND X11_Xtst_FOUND)
    add_executable(posemls_bench_window window_bench.cpp latency_probe.cpp xtest_input.cpp pipeline_scene.cpp)
    target_link_libraries(posemls_bench_window PRIVATE posemls::ui posemls_test_paths posemls_warnings posemls_optimise
                                                       X11::X11 X11::Xtst)
    if(POSEMLS_XVFB_RUN)
      add_test(NAME bench.window_quick_smoke
        COMMAND ${POSEMLS_XVFB_RUN} -a -s "-screen 0 1600x1200x24" $<TARGET_FILE:posemls_bench_window> --quick)
      set_tests_properties(bench.window_quick_smoke PROPERTIES LABELS bench TIMEOUT 600
        ENVIRONMENT "QT_QPA_PLATFORM=xcb" RESOURCE_LOCK xvfb)
    endif()
  endif()
endif()
# Motion import (BVH, a glTF skin) beside Blender's importers (issue 35).
add_executable(posemls_bench_import import_bench.cpp timing.cpp)
target_include_directories(posemls_bench_import PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(posemls_bench_import PRIVATE posemls::core posemls_test_paths nlohmann_json::nlohmann_json
  posemls_warnings posemls_optimise)
add_test(NAME bench.import_quick_smoke COMMAND posemls_bench_import --quick)
set_tests_properties(bench.import_quick_smoke PROPERTIES LABELS bench TIMEOUT 600)
