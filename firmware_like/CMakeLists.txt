# The controller side. Depends on hal/ interfaces and the standard library only: nothing here
# includes DDS, Simbody or OpenCV headers.
add_subdirectory(nn)  # the static-allocation CNN
add_subdirectory(cells)    # spatial cells: the labels (boundary, head direction, grid)
add_subdirectory(learn)    # the learner's replay buffer and data augmentation
add_subdirectory(nav)      # navigation policies and the safety layer
add_subdirectory(control)  # the fixed-rate loop, timing, input monitor, learner, controller
add_subdirectory(app)      # bcnav-controller
