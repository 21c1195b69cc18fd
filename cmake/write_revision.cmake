# Writes the source revision header (bcnav_revision.hpp) from `git describe`, at every build:
# run at configure time only, a rebuild after new commits would keep naming the old revision
# in every recording and result. The file is rewritten only when the revision changes, so an
# unchanged revision rebuilds nothing.
# In: SOURCE_DIR (the repository), OUTPUT (the header), GIT (git, may be empty).
set(revision "unknown")
if(GIT)
  execute_process(COMMAND ${GIT} describe --always --dirty --abbrev=12
                  WORKING_DIRECTORY ${SOURCE_DIR} OUTPUT_VARIABLE git_revision
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE git_result)
  if(git_result EQUAL 0 AND git_revision)
    set(revision ${git_revision})
  endif()
endif()
set(text "// Generated at build time by cmake/write_revision.cmake: do not edit.
#pragma once
namespace bcnav {
inline constexpr const char* kRevision = \"${revision}\";
}  // namespace bcnav
")
set(current "")
if(EXISTS ${OUTPUT})
  file(READ ${OUTPUT} current)
endif()
if(NOT current STREQUAL text)
  file(WRITE ${OUTPUT} "${text}")
endif()
