# The recorder's write queue (tools/record/write_queue) under load from several threads. Built
# from its source file, since bcnav-record is a program and tools/ is not in the sanitizer
# builds; label tsan: it runs in the ThreadSanitizer pass too.
bcnav_gtest(test_write_queue LABEL unit tsan
  SOURCES test_write_queue.cpp ${PROJECT_SOURCE_DIR}/tools/record/write_queue.cpp
  LIBS bcnav_mcap bcnav_test_files Threads::Threads)
