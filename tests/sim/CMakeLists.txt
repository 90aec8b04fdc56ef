guidesim_test(sim_mass_test SOURCES mass_test.cpp LIBS guidesim_sim)
guidesim_test(sim_impact_test SOURCES impact_test.cpp LIBS guidesim_sim)
guidesim_test(sim_world_test SOURCES world_test.cpp LIBS guidesim_sim)
guidesim_test(sim_contact_test SOURCES contact_test.cpp LIBS guidesim_sim)
guidesim_test(sim_mesh_mass_test SOURCES mesh_mass_test.cpp LIBS guidesim_sim guidesim_io)
guidesim_test(sim_mesh_contact_test SOURCES mesh_contact_test.cpp LIBS guidesim_sim)
guidesim_test(sim_guidance_test SOURCES guidance_test.cpp LIBS guidesim_sim)
guidesim_test(sim_scene_test SOURCES scene_test.cpp LIBS guidesim_sim)
guidesim_test(sim_joint_test SOURCES joint_test.cpp LIBS guidesim_sim)
guidesim_test(sim_bird_test SOURCES bird_test.cpp LIBS guidesim_sim)
guidesim_test(sim_rest_test SOURCES rest_test.cpp LIBS guidesim_sim)
guidesim_test(sim_guidance_trust_test SOURCES guidance_trust_test.cpp LIBS guidesim_sim)
guidesim_test(sim_guard_test SOURCES guard_test.cpp LIBS guidesim_sim)
guidesim_test(sim_restart_test SOURCES restart_test.cpp LIBS guidesim_sim guidesim_scene)
guidesim_test(sim_determinism_test SOURCES determinism_test.cpp LIBS guidesim_sim guidesim_scene)
guidesim_test(sim_contact_softness_test SOURCES contact_softness_test.cpp LIBS guidesim_sim)
guidesim_test(sim_deformable_test SOURCES deformable_test.cpp LIBS guidesim_sim)
guidesim_test(sim_advice_test SOURCES advice_test.cpp LIBS guidesim_sim guidesim_scene)
guidesim_test(sim_timed_target_world_test SOURCES timed_target_world_test.cpp LIBS guidesim_sim)
guidesim_test(sim_samples_test SOURCES samples_test.cpp LIBS guidesim_sim guidesim_scene)
guidesim_test(sim_rotation_sync_test SOURCES rotation_sync_test.cpp LIBS guidesim_sim guidesim_scene)
guidesim_test(sim_sync_group_test SOURCES sync_group_test.cpp LIBS guidesim_sim guidesim_scene)
guidesim_test(sim_script_test SOURCES script_test.cpp LIBS guidesim_sim guidesim_scene)
guidesim_test(sim_limits_test SOURCES limits_test.cpp LIBS guidesim_sim)
guidesim_test(sim_energy_audit_test SOURCES energy_audit_test.cpp LIBS guidesim_sim)
guidesim_test(sim_contact_report_test SOURCES contact_report_test.cpp LIBS guidesim_sim guidesim_scene)
guidesim_test(sim_support_test SOURCES support_test.cpp LIBS guidesim_sim guidesim_scene)
guidesim_test(sim_rotation_keys_test SOURCES rotation_keys_test.cpp LIBS guidesim_sim guidesim_scene)
guidesim_test(sim_stack_test SOURCES stack_test.cpp LIBS guidesim_sim)

# The physics fuzzer (tests/sim/physics_fuzz.cpp): random valid scenes held to the physics'
# invariants, after the kept failing cases of tests/sim/physics_fuzz_cases. In CI a fixed
# budget of 100 scenes (seeds 1 to 100: the same scenes on every machine, about 15 s in Release; 10 under the sanitizers, where a scene costs about 15 times more);
# to explore further, run build/tests/sim/physics_fuzz --seconds 600 --seed N. It prints how
# many scenes ran; a failing scene is saved in the build folder's physics_fuzz_failures/ (keep
# it in physics_fuzz_cases/ once fixed; tests/sim/physics_fuzz_open/ holds those not fixed yet).
add_executable(physics_fuzz physics_fuzz.cpp)
target_link_libraries(physics_fuzz PRIVATE guidesim_sim guidesim_scene guidesim_warnings)
target_compile_definitions(physics_fuzz PRIVATE GUIDESIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Under the sanitizers a scene costs about 15 times more: the first 10 seeds there (20 took
# 131 s with three sweeps per substep), after the kept cases.
if(GUIDESIM_SANITIZE)
  set(GUIDESIM_PHYSICS_FUZZ_COUNT 10)
else()
  set(GUIDESIM_PHYSICS_FUZZ_COUNT 100)
endif()
add_test(NAME physics_fuzz COMMAND physics_fuzz --count ${GUIDESIM_PHYSICS_FUZZ_COUNT} --seed 1
  --failures ${PROJECT_BINARY_DIR}/physics_fuzz_failures)
set_tests_properties(physics_fuzz PROPERTIES LABELS physics_fuzz TIMEOUT 600)
