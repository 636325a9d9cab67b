# The command-line driver: the only place outside continuum/ with deal.II
# (ParameterHandler, MPI for the studies' replicas).
add_executable(granscale main.cc input.cc input_homogeneous.cc input_walled.cc walled_scene_file.cc input_double_well.cc input_continuum.cc input_navier_stokes.cc parameter_sections.cc prm_text.cc study.cc study_profiles.cc study_profile_analysis.cc study_profile_replicas.cc study_sweep.cc study_regime_map.cc study_hcs.cc study_hcs_pairing.cc study_bed_2d.cc study_bed_2d_pairing.cc particle_pairing.cc cg.cc)
target_link_libraries(granscale granscale_scenes granscale_continuum)
target_compile_definitions(granscale PRIVATE
  GRANSCALE_PYTHON_EXECUTABLE="${GRANSCALE_PYTHON}"
  GRANSCALE_REPORT_SCRIPT="${PROJECT_SOURCE_DIR}/studies/report.py"
  GRANSCALE_STUDIES_DIR="${PROJECT_SOURCE_DIR}/studies")
deal_ii_setup_target(granscale)
set_target_properties(granscale PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
