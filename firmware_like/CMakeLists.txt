# The controller side. Depends on hal/ interfaces and the standard library only: nothing here
# includes DDS, Simbody or OpenCV headers.
add_subdirectory(nn)  # the static-allocation CNN
