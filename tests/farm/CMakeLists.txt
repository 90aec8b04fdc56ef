# The Slurm render farm scripts (scripts/farm-submit.sh, farm-job.sh, batch.sh).
# Without a cluster: the dry run's sbatch lines, the checks and refusals.
add_test(NAME farm_submit_dry_run COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/farm_submit_test.sh
  ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/app/guidesim)
set_tests_properties(farm_submit_dry_run PROPERTIES TIMEOUT 120)
# Against a real Slurm: a single-node cluster on localhost that the test starts and stops
# itself (munged, slurmctld, slurmd; about 25 s). Root only: exit 77 (skipped) otherwise. One
# such cluster at a time (RESOURCE_LOCK); label "client", a real client's check.
add_test(NAME farm_slurm COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh
  ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/app/guidesim)
set_tests_properties(farm_slurm PROPERTIES LABELS "farm;client" RESOURCE_LOCK slurm TIMEOUT 300
  SKIP_RETURN_CODE 77)
