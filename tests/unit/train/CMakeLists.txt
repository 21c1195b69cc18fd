# train: bcnav-train's sample building (labels, frame-rate filter, area resize), the split by
# world, the validation measures, and the command end to end on synthetic recordings made in
# the tests (train two epochs, eval, exit code 2 on bad input).
if(TARGET bcnav_train)
  bcnav_gtest(test_train LABEL unit
    SOURCES test_frame_resize.cpp test_recording_samples.cpp test_world_split.cpp
            test_inputs.cpp test_evaluation.cpp test_progress_bar.cpp test_train_command.cpp
    LIBS bcnav_train bcnav_analysis bcnav_mcap bcnav_msgs bcnav_cells bcnav_nn opencv_imgcodecs
         bcnav_test_files)
endif()
