# bcnav-train: offline minibatch training of the CNN on recorded runs (MCAP recordings or
# bcnav-experiment folders), validated on held-out worlds, and `bcnav-train eval` to score
# frozen weights on recordings.
#  bcnav_train: everything but main(), so the unit tests run the commands in-process.
add_library(bcnav_train STATIC
  frame_resize.cpp       # area averaging to the network's input size
  sample_set.cpp         # frames + labels + world per sample
  recording_samples.cpp  # one recording -> samples, as the controller labels them
  inputs.cpp             # INPUTs: recordings and experiment folders -> recordings with worlds
  world_split.cpp        # validation split by world
  evaluation.cpp         # MSEs, per-cell-mean predictor, blocked-ahead agreement
  epoch_trainer.cpp      # shuffled minibatch epochs with augmentation
  progress_bar.cpp       # the stderr progress line
  learning_curve.cpp     # curve.png
  metrics_json.cpp       # summary.json / eval --json pieces
  command_options.cpp    # the command line
  run_setup.cpp          # samples + network, shared by train and eval
  train_run.cpp          # the training command
  eval_run.cpp           # the eval command
  command.cpp)           # parse, run, exit codes
target_link_libraries(bcnav_train
  PUBLIC bcnav_nn bcnav_cells bcnav_control bcnav_learn bcnav_analysis bcnav_replay_core nlohmann_json::nlohmann_json
  PRIVATE bcnav_hal_convert bcnav_msgs bcnav_mcap bcnav_report_plot opencv_imgcodecs bcnav_version
          CLI11::CLI11)
bcnav_project_target(bcnav_train)

add_executable(bcnav-train main.cpp)
target_link_libraries(bcnav-train PRIVATE bcnav_train)
bcnav_project_target(bcnav-train)
