# The engine: no Qt. Sources are listed explicitly, one concept per file pair.
add_library(posemls_core STATIC
  src/animation.cpp
  src/animation_json.cpp
  src/bake.cpp
  src/morph_targets.cpp
  src/gltf_export.cpp
  src/gltf_writer.cpp
  src/handle_nodes.cpp
  src/pose_ops.cpp
  src/atomic_file.cpp
  src/deformation_metrics.cpp
  src/deformer.cpp
  src/edge_graph.cpp
  src/pose.cpp
  src/project.cpp
  src/project_mesh.cpp
  src/rig.cpp
  src/rig_io.cpp
  src/rig_json.cpp
  src/rig_ops.cpp
  src/rig_fit.cpp
  src/mesh_queries.cpp
  src/weights.cpp
  src/mesh.cpp
  src/mesh_io.cpp
  src/mesh_text.cpp
  src/obj_check.cpp
  src/ply_header.cpp
  src/ply_check.cpp
  src/off_check.cpp
  src/stl_check.cpp
  src/openmesh_import.cpp
  src/mesh_writers.cpp
  src/mesh_io_gltf.cpp
  src/mesh_report.cpp
  src/figure.cpp
  src/marching_cubes.cpp
)
add_library(posemls::core ALIAS posemls_core)
target_include_directories(posemls_core PUBLIC include PRIVATE src)
target_link_libraries(posemls_core
  PUBLIC Eigen3::Eigen Threads::Threads OpenMP::OpenMP_CXX
  PRIVATE OpenMeshCore TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json posemls_warnings posemls_optimise posemls_sanitize)
target_compile_definitions(posemls_core PUBLIC _USE_MATH_DEFINES)
set_target_properties(posemls_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
