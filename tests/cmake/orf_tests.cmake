# Online Random Forest tests (issue 5).  The split-rule tests drive one tree through the
# module's internal headers, hence the extra include directory.
otl_add_test(otl_orf_tests
  SOURCES test_orf_split.cpp test_orf_learning.cpp test_orf_model.cpp test_orf_hostile.cpp test_orf_lifetime.cpp
  LIBS otl::orf otl::alloc_counter)
target_include_directories(otl_orf_tests PRIVATE ${PROJECT_SOURCE_DIR}/lib/orf/src)
otl_report_skips(otl_orf_tests)

# The classifier commands end to end (host builds with the otl tool): synthetic data,
# train with a checkpoint, resume, predict, inspect, verify; bad files must fail cleanly.
if(TARGET otl AND NOT CMAKE_CROSSCOMPILING)
  set(_orf_dir "${CMAKE_CURRENT_BINARY_DIR}/orf-cli")
  file(MAKE_DIRECTORY "${_orf_dir}")
  file(WRITE "${_orf_dir}/bad.libsvm" "0 1:0.5\n7 1:0.5\n")
  set(_orf_forest --trees 10 --tests 10 --counter 10 --nodes 127)
  add_test(NAME otl_cli_orf_synth COMMAND otl orf-synth ${_orf_dir}/train.libsvm ${_orf_dir}/test.libsvm
           --train-samples 300 --test-samples 200)
  add_test(NAME otl_cli_orf_train COMMAND otl orf-train ${_orf_dir}/train.libsvm --out ${_orf_dir}/model.otlm
           --checkpoint-out ${_orf_dir}/ckpt.otlc ${_orf_forest})
  add_test(NAME otl_cli_orf_resume COMMAND otl orf-train ${_orf_dir}/train.libsvm --resume ${_orf_dir}/ckpt.otlc
           --epochs 2 --out ${_orf_dir}/model2.otlm)
  add_test(NAME otl_cli_orf_predict COMMAND otl orf-predict --model ${_orf_dir}/model2.otlm ${_orf_dir}/test.libsvm
           --predictions ${_orf_dir}/predictions.txt)
  add_test(NAME otl_cli_orf_curve COMMAND otl orf-curve ${_orf_dir}/train.libsvm ${_orf_dir}/test.libsvm
           --step 100 --steps 3 --seeds 2 ${_orf_forest} --json ${_orf_dir}/curve.json)
  add_test(NAME otl_cli_model_info COMMAND otl model info ${_orf_dir}/model.otlm)
  add_test(NAME otl_cli_model_verify COMMAND otl model verify ${_orf_dir}/model.otlm)
  add_test(NAME otl_cli_model_verify_checkpoint COMMAND otl model verify ${_orf_dir}/ckpt.otlc)
  set_tests_properties(otl_cli_orf_synth PROPERTIES FIXTURES_SETUP orf_data)
  set_tests_properties(otl_cli_orf_train PROPERTIES FIXTURES_REQUIRED orf_data FIXTURES_SETUP orf_model)
  set_tests_properties(otl_cli_orf_resume PROPERTIES FIXTURES_REQUIRED orf_model FIXTURES_SETUP orf_model2)
  set_tests_properties(otl_cli_orf_predict PROPERTIES FIXTURES_REQUIRED "orf_data;orf_model2"
                       PASS_REGULAR_EXPRESSION "accuracy 0\\.[5-9]")
  set_tests_properties(otl_cli_orf_curve PROPERTIES FIXTURES_REQUIRED orf_data PASS_REGULAR_EXPRESSION "     300  0\\.")
  set_tests_properties(otl_cli_model_info PROPERTIES FIXTURES_REQUIRED orf_model PASS_REGULAR_EXPRESSION "leaves per depth")
  set_tests_properties(otl_cli_model_verify otl_cli_model_verify_checkpoint PROPERTIES FIXTURES_REQUIRED orf_model
                       PASS_REGULAR_EXPRESSION ": ok")
  # Hostile inputs: a text file as a model, a missing file, a bad LIBSVM line.
  add_test(NAME otl_cli_model_verify_rejects_text COMMAND otl model verify ${_orf_dir}/train.libsvm)
  add_test(NAME otl_cli_orf_predict_rejects_text_model COMMAND otl orf-predict --model ${_orf_dir}/test.libsvm
           ${_orf_dir}/test.libsvm)
  add_test(NAME otl_cli_model_verify_missing COMMAND otl model verify ${_orf_dir}/missing.otlm)
  add_test(NAME otl_cli_orf_train_bad_line COMMAND otl orf-train ${_orf_dir}/bad.libsvm --out ${_orf_dir}/never.otlm)
  add_test(NAME otl_cli_orf_train_bad_line_message COMMAND otl orf-train ${_orf_dir}/bad.libsvm --out ${_orf_dir}/never.otlm)
  set_tests_properties(otl_cli_model_verify_rejects_text otl_cli_orf_predict_rejects_text_model
                       otl_cli_model_verify_missing otl_cli_orf_train_bad_line
                       PROPERTIES WILL_FAIL TRUE FIXTURES_REQUIRED orf_data)
  set_tests_properties(otl_cli_orf_train_bad_line_message PROPERTIES PASS_REGULAR_EXPRESSION "bad\\.libsvm:2: label")
endif()
