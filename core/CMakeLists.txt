# The engine: no Qt. Sources are listed explicitly, one folder per subsystem
# (docs/ARCHITECTURE.md says what lives where).
add_library(posemls_core STATIC
  src/animation/animation.cpp
  src/animation/auto_key.cpp
  src/animation/animation_editing.cpp
  src/animation/animation_json.cpp
  src/animation/animation_sampling.cpp
  src/animation/bake.cpp
  src/animation/foot_plant.cpp
  src/animation/pose_evaluation.cpp
  src/base/atomic_file.cpp
  src/base/input_file.cpp
  src/export/gltf_export.cpp
  src/export/gltf_writer.cpp
  src/export/handle_nodes.cpp
  src/export/morph_targets.cpp
  src/export/skin_fit.cpp
  src/export/skin_terms.cpp
  src/export/skinned_gltf.cpp
  src/figure/figure.cpp
  src/import/bvh.cpp
  src/import/gltf_animation.cpp
  src/import/gltf_motion.cpp
  src/import/motion_capture.cpp
  src/import/gltf_skin.cpp
  src/import/motion_retarget.cpp
  src/figure/marching_cubes.cpp
  src/mesh/first_bytes_check.cpp
  src/mesh/geometry.cpp
  src/mesh/mesh.cpp
  src/mesh/mesh_io.cpp
  src/mesh/gltf_model.cpp
  src/mesh/mesh_io_gltf.cpp
  src/mesh/mesh_queries.cpp
  src/mesh/mesh_report.cpp
  src/mesh/mesh_orientation.cpp
  src/mesh/mesh_up_axis.cpp
  src/mesh/mesh_text.cpp
  src/mesh/mesh_writers.cpp
  src/mesh/obj_check.cpp
  src/mesh/off_check.cpp
  src/mesh/openmesh_import.cpp
  src/mesh/ply_check.cpp
  src/mesh/ply_header.cpp
  src/mesh/stl_check.cpp
  src/mesh/vertex_normals.cpp
  src/mesh/weld.cpp
  src/mesh/decimate.cpp
  src/mesh/spatial_order.cpp
  src/mls/deformation_metrics.cpp
  src/mls/deformer.cpp
  src/mls/edge_graph.cpp
  src/mls/handle.cpp
  src/mls/rigidity_report.cpp
  src/mls/weights.cpp
  src/mls/heat_weights.cpp
  src/mls/cotan_laplacian.cpp
  src/mls/arap_refiner.cpp
  src/project/project.cpp
  src/project/project_from_skin.cpp
  src/project/mesh_frame.cpp
  src/project/project_mesh.cpp
  src/rig/fit_markers.cpp
  src/rig/ik.cpp
  src/rig/ik_chains.cpp
  src/rig/pose.cpp
  src/rig/pose_ops.cpp
  src/rig/rig.cpp
  src/rig/rig_fit.cpp
  src/rig/rig_chains.cpp
  src/rig/rig_io.cpp
  src/rig/rig_json.cpp
  src/rig/rig_ops.cpp
  src/rig/rotation_angles.cpp
  src/shape/character_axes.cpp
  src/shape/shape_analysis.cpp
  src/shape/shape_extremities.cpp
  src/shape/shape_frame.cpp
  src/shape/shape_graph.cpp
)
add_library(posemls::core ALIAS posemls_core)
target_include_directories(posemls_core PUBLIC include PRIVATE src)
target_link_libraries(posemls_core
  PUBLIC Eigen3::Eigen Threads::Threads OpenMP::OpenMP_CXX
  PRIVATE OpenMeshCore OpenMeshTools TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json nanoflann::nanoflann posemls_warnings posemls_optimise posemls_sanitize)
target_compile_definitions(posemls_core PUBLIC _USE_MATH_DEFINES)
set_target_properties(posemls_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
