# report: the plotting primitives and the page writer (test_report_plot), and bcnav-report's
# work over a small synthetic experiment folder (test_report_folder).
if(TARGET bcnav_report_plot)
  bcnav_gtest(test_report_plot LABEL unit
    SOURCES test_plot.cpp test_html.cpp
    LIBS bcnav_report)
endif()
if(TARGET bcnav_report)
  bcnav_gtest(test_report_folder LABEL unit
    SOURCES test_report_folder.cpp
    LIBS bcnav_report bcnav_analysis bcnav_mcap bcnav_msgs bcnav_cells bcnav_test_files)
endif()
