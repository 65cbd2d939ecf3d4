# Fleet merge and model format stability (issue 20): the merge library call, and the golden
# model and checkpoint files of tests/data/golden, read from the source tree on the host and
# under qemu (user-mode emulation sees the host's files); the Cortex-M7 image reads them
# embedded (ports/baremetal/golden_check.cpp), so on every target.
otl_add_test(otl_orf_fleet_tests
  SOURCES test_orf_merge.cpp test_orf_golden.cpp
  LIBS otl::orf otl::alloc_counter)
target_compile_definitions(otl_orf_fleet_tests PRIVATE OTL_GOLDEN_DIR="${PROJECT_SOURCE_DIR}/tests/data/golden")
target_include_directories(otl_orf_fleet_tests PRIVATE "${PROJECT_SOURCE_DIR}/tests/data/golden")  # golden_run.hpp

# `otl model merge` end to end on the golden checkpoints (host builds with the otl tool):
# a merge (the v2 copy of the same run is a duplicate of every v3 tree) and its read-back,
# the refusal of a file that is no checkpoint, and misuse.
if(TARGET otl AND NOT CMAKE_CROSSCOMPILING)
  set(_merge_dir "${CMAKE_CURRENT_BINARY_DIR}/orf-merge-cli")
  set(_golden "${PROJECT_SOURCE_DIR}/tests/data/golden")
  file(MAKE_DIRECTORY "${_merge_dir}")
  add_test(NAME otl_cli_model_merge
           COMMAND otl model merge ${_golden}/checkpoint-v3.otlc ${_golden}/checkpoint-v2.otlc
                   --out ${_merge_dir}/m.ckpt --model-out ${_merge_dir}/m.otlm)
  set_tests_properties(otl_cli_model_merge PROPERTIES FIXTURES_SETUP orf_merged
                       PASS_REGULAR_EXPRESSION "merged 2 checkpoint\\(s\\) into 6 trees: .*checkpoint-v3.otlc 6, .*checkpoint-v2.otlc 0, fresh 0")
  add_test(NAME otl_cli_model_merge_verify COMMAND otl model verify ${_merge_dir}/m.ckpt)
  add_test(NAME otl_cli_model_merge_verify_model COMMAND otl model verify ${_merge_dir}/m.otlm)
  set_tests_properties(otl_cli_model_merge_verify otl_cli_model_merge_verify_model PROPERTIES
                       FIXTURES_REQUIRED orf_merged PASS_REGULAR_EXPRESSION ": ok")
  add_test(NAME otl_cli_model_merge_rejects_model
           COMMAND otl model merge ${_golden}/checkpoint-v3.otlc ${_golden}/model-v1.otlm --out ${_merge_dir}/never.ckpt)
  set_tests_properties(otl_cli_model_merge_rejects_model PROPERTIES
                       PASS_REGULAR_EXPRESSION "model-v1.otlm: not a usable checkpoint \\(bad_magic\\)")
  add_test(NAME otl_cli_model_merge_rejects_model_exit
           COMMAND otl model merge ${_golden}/checkpoint-v3.otlc ${_golden}/model-v1.otlm --out ${_merge_dir}/never.ckpt)
  add_test(NAME otl_cli_model_merge_needs_out COMMAND otl model merge ${_golden}/checkpoint-v3.otlc)
  # `otl model info` names the writer's release (the stamp of the newer formats) and the content
  # fingerprint, the same for the golden run in every format.
  add_test(NAME otl_cli_model_info_writer COMMAND otl model info ${_golden}/model-v2.otlm)
  set_tests_properties(otl_cli_model_info_writer PROPERTIES
                       PASS_REGULAR_EXPRESSION "compact model v2: .*writer otl 0\\.3\\.0, content fingerprint ab5a6aa5")
  add_test(NAME otl_cli_model_info_writer_not_recorded COMMAND otl model info ${_golden}/model-v1.otlm)
  set_tests_properties(otl_cli_model_info_writer_not_recorded PROPERTIES PASS_REGULAR_EXPRESSION
                       "compact model v1: .*writer not recorded in compact model format 1 \\(written from otl 0\\.1\\.0 on\\), content fingerprint ab5a6aa5")
  add_test(NAME otl_cli_model_info_checkpoint_writer COMMAND otl model info ${_golden}/checkpoint-v4.otlc)
  set_tests_properties(otl_cli_model_info_checkpoint_writer PROPERTIES
                       PASS_REGULAR_EXPRESSION "checkpoint v4: .*writer otl 0\\.3\\.0, content fingerprint 0a587e64")
  add_test(NAME otl_cli_model_merge_v4 COMMAND otl model merge ${_golden}/checkpoint-v4.otlc ${_golden}/checkpoint-v3.otlc
                                                 --out ${_merge_dir}/m4.ckpt)
  set_tests_properties(otl_cli_model_merge_v4 PROPERTIES
                       PASS_REGULAR_EXPRESSION "merged 2 checkpoint\\(s\\) into 6 trees: .*checkpoint-v4.otlc 6, .*checkpoint-v3.otlc 0, fresh 0")
  set_tests_properties(otl_cli_model_merge_rejects_model_exit otl_cli_model_merge_needs_out PROPERTIES WILL_FAIL TRUE)
endif()
