# bcnav-report: the figures (PNG, drawn with OpenCV) and the HTML page of an experiment folder.
#  bcnav_report_plot: the plotting primitives (canvas, ticks, axes, colour map, polar plot);
#    OpenCV only, so its tests need nothing else.
#  bcnav_report: the figures and the page over the analysis library's tracks and results.
add_library(bcnav_report_plot STATIC
  plot/canvas.cpp     # white image, aligned and rotated text, stacking panels
  plot/ticks.cpp      # nice tick positions and labels
  plot/colormap.cpp   # viridis and the colour bar
  plot/axes.cpp       # data -> pixels, frame, lines, points, bars, legend
  plot/polar.cpp)     # egocentric polar plot of the cells
target_link_libraries(bcnav_report_plot PUBLIC opencv_core opencv_imgproc)
bcnav_project_target(bcnav_report_plot)

add_library(bcnav_report STATIC
  html.cpp                     # the page: escaping, results.md tables, figures
  stats.cpp                    # moving average, percentile
  results_file.cpp             # results.json/.md: computed when missing, read back
  camera_frames.cpp            # camera frames + their activations from the MCAP
  figures/map_panel.cpp        # top-down map with coloured points and a colour bar
  figures/training_loss.cpp    # Figure 5
  figures/allocentric_map.cpp  # Figure 6
  figures/loss_map.cpp         # Figure 7
  figures/grid_map.cpp         # Figure 8
  figures/camera_polar.cpp     # camera frames beside polar plots
  figures/variant_bars.cpp     # per-variant bars
  report.cpp)                  # which runs go into which figure; the page
target_link_libraries(bcnav_report
  PUBLIC bcnav_report_plot bcnav_analysis bcnav_sim_world opencv_imgcodecs
  PRIVATE bcnav_replay_core bcnav_msgs bcnav_cells)
bcnav_project_target(bcnav_report)

add_executable(bcnav-report main.cpp)
target_link_libraries(bcnav-report PRIVATE bcnav_report CLI11::CLI11)
bcnav_project_target(bcnav-report)
