# A real single-node Slurm, started and stopped by the script; skipped (77) where it cannot start.
add_test(NAME slurm_clean
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_clean_test.sh $<TARGET_FILE:dor> ${CMAKE_SOURCE_DIR})
set_tests_properties(slurm_clean PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
