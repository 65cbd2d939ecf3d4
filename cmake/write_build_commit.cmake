# cmake -D SOURCE_DIR=... -D OUT=... -P write_build_commit.cmake: writes OUT with the git
# commit the host tools are built from (rewritten only when it changes, so an unchanged
# commit rebuilds nothing).  "unknown" outside a git checkout.
execute_process(COMMAND git -C ${SOURCE_DIR} rev-parse --short=12 HEAD OUTPUT_VARIABLE commit
                OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR commit STREQUAL "")
  set(commit "unknown")
endif()
execute_process(COMMAND git -C ${SOURCE_DIR} status --porcelain --untracked-files=no OUTPUT_VARIABLE dirty
                ERROR_QUIET)
if(NOT dirty STREQUAL "")
  set(commit "${commit}+changes")
endif()
set(text "#pragma once\n// Generated at build time by cmake/write_build_commit.cmake.\nnamespace otl::host {\nconstexpr const char kBuildCommit[] = \"${commit}\";\n}  // namespace otl::host\n")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
endif()
if(NOT old STREQUAL text)
  file(WRITE ${OUT} "${text}")
endif()
