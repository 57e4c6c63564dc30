# Simulation tests (owned by the sim work). Each executable states laws the solver obeys.
set(_sim ${CMAKE_CURRENT_LIST_DIR})
pyrograph_add_test(NAME sim_pse_diffuses_at_the_parameter_rate SOURCES ${_sim}/test_pse.cpp LIBS pyrograph::core)
pyrograph_add_test(NAME sim_the_subgrid_model_drains_enstrophy_and_conserves_vorticity SOURCES ${_sim}/test_subgrid.cpp
                   LIBS pyrograph::core)
pyrograph_add_test(NAME sim_computing_only_the_grid_points_particles_read_changes_no_result
                   SOURCES ${_sim}/test_grid_fill.cpp LIBS pyrograph::core)
pyrograph_add_test(NAME sim_stretching_conserves_total_vorticity SOURCES ${_sim}/test_stretch.cpp LIBS pyrograph::core)
# The stretch test also checks the stage's core-internal matrix exponential against closed forms.
target_include_directories(sim_stretching_conserves_total_vorticity PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
pyrograph_add_test(NAME sim_combustion_follows_its_rate_laws SOURCES ${_sim}/test_combustion.cpp LIBS pyrograph::core)
pyrograph_add_test(NAME sim_hot_fluid_and_heated_bodies_rise SOURCES ${_sim}/test_buoyancy.cpp LIBS pyrograph::core)
pyrograph_add_test(NAME sim_emitters_and_caps_keep_their_counts SOURCES ${_sim}/test_particle_ops.cpp LIBS pyrograph::core)
pyrograph_add_test(NAME sim_results_at_1_and_2_threads_are_bitwise_identical SOURCES ${_sim}/test_threads.cpp
                   LIBS pyrograph::core LABELS threads)
pyrograph_add_test(NAME sim_invalid_descriptions_are_refused_naming_the_field SOURCES ${_sim}/test_validation.cpp
                   LIBS pyrograph::core)
# The PSE test also checks the core-internal neighbour search it stands on.
target_include_directories(sim_pse_diffuses_at_the_parameter_rate PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
pyrograph_add_test(NAME sim_tracers_by_adams_bashforth_converge_at_second_order SOURCES ${_sim}/test_advection.cpp
                   LIBS pyrograph::core)
pyrograph_add_test(NAME sim_grid_samplers_reproduce_linear_fields_and_clamp_outside_the_grid
                   SOURCES ${_sim}/test_grid_sampling.cpp LIBS pyrograph::core)
pyrograph_add_test(NAME sim_auto_mollification_bounds_a_vortons_self_push_and_keeps_the_far_flow
                   SOURCES ${_sim}/test_auto_mollify.cpp LIBS pyrograph::core)
pyrograph_add_test(NAME sim_eight_lane_helpers_agree_with_lane_by_lane_code SOURCES ${_sim}/test_lanes8.cpp
                   LIBS pyrograph::core)
pyrograph_add_test(NAME sim_body_forces_add_their_curl_to_the_vorticity SOURCES ${_sim}/test_forces.cpp
                   LIBS pyrograph::core)
# The forces test also checks the core-internal eight-lane sine and cosine.
target_include_directories(sim_body_forces_add_their_curl_to_the_vorticity PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
