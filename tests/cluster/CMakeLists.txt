# Campaigns on a Slurm cluster (issue 18, docs/cluster.md): a real Slurm (munged, slurmctld and
# two slurmd, each node in its own network namespace) stood up in a temporary directory, a
# campaign submitted with `clearance submit`, the merged database compared row by row with a
# single-process run (db_digest), a shard killed and requeued. Needs root and slurm-wlm; without
# them the test reports SKIPPED (exit 77), never a silent pass.
add_executable(db_digest db_digest.cc)
target_link_libraries(db_digest PRIVATE clearrig_db)
clearrig_set_warnings(db_digest)
if(TARGET clearance)
  add_test(NAME cluster_slurm
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster_test.sh $<TARGET_FILE:clearance>
      $<TARGET_FILE:db_digest> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cluster-slurm)
  set_tests_properties(cluster_slurm PROPERTIES LABELS cluster TIMEOUT 900 SKIP_RETURN_CODE 77
    RUN_SERIAL TRUE)
endif()
