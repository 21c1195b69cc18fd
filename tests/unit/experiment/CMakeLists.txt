# The experiment's plan (tools/experiment/protocol.cpp): pure, no processes.
if(TARGET bcnav_experiment_plan)
  bcnav_gtest(test_experiment_plan LABEL unit
    SOURCES test_protocol.cpp
    LIBS bcnav_experiment_plan)
endif()

# --generated-train-worlds: the worlds written before the plan, the plan over the files, and
# the dry run of bcnav-experiment listing them.
if(TARGET bcnav_experiment_worlds)
  bcnav_gtest(test_experiment_generated_worlds LABEL unit
    SOURCES test_generated_worlds.cpp
    LIBS bcnav_experiment_worlds)
endif()
if(TARGET bcnav-experiment)
  set(_dry ${CMAKE_CURRENT_BINARY_DIR}/generated_dry_run)
  add_test(NAME bcnav_experiment.generated_dry_run
           COMMAND bcnav-experiment --dry-run --protocol smoke --domain 0 --jobs 1
                   --generated-train-worlds 2 --generated-seed 5 --out ${_dry}/replace)
  set_tests_properties(bcnav_experiment.generated_dry_run PROPERTIES
    PASS_REGULAR_EXPRESSION "train/c1-gen_5_0  world [^ ]*/replace/worlds/gen_5_0[.]yaml.*train/c1-gen_5_1  world [^ ]*/replace/worlds/gen_5_1[.]yaml.*train/c3-gen_5_1 "
    FAIL_REGULAR_EXPRESSION "train_open_square")
  add_test(NAME bcnav_experiment.add_generated_dry_run
           COMMAND bcnav-experiment --dry-run --protocol smoke --domain 0 --jobs 1
                   --add-generated-train-worlds 1 --out ${_dry}/add)
  set_tests_properties(bcnav_experiment.add_generated_dry_run PROPERTIES
    PASS_REGULAR_EXPRESSION "c1-train_partitions .*c1-gen_1_0  world [^ ]*/add/worlds/gen_1_0[.]yaml.*c2-train_open_square")
  add_test(NAME bcnav_experiment.generated_excludes_train_worlds
           COMMAND bcnav-experiment --dry-run --generated-train-worlds 2 --train-worlds train_maze
                   --out ${_dry}/refused)
  set_tests_properties(bcnav_experiment.generated_excludes_train_worlds PROPERTIES
    PASS_REGULAR_EXPRESSION "--generated-train-worlds replaces the training worlds")
  set_tests_properties(bcnav_experiment.generated_dry_run bcnav_experiment.add_generated_dry_run
                       bcnav_experiment.generated_excludes_train_worlds
                       PROPERTIES LABELS unit TIMEOUT 60)
endif()

# One run's supervision with stand-in programs (shell scripts): the start-up retry.
if(TARGET bcnav_experiment_runner)
  bcnav_gtest(test_run_executor LABEL unit
    SOURCES test_run_executor.cpp
    LIBS bcnav_experiment_runner bcnav_test_files)
endif()
