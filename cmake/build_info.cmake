# Run at every build (cmake -P): writes OUTPUT, the source file of the
# program's git commit, rewriting it only when the commit changes, so that a
# build without changes compiles nothing. Outside a git checkout the commit
# is MONOSL_GIT_COMMIT from the environment, or "unknown".
#   cmake -DSOURCE_DIR=… -DOUTPUT=…/build_info.cc -P build_info.cmake
set(commit "$ENV{MONOSL_GIT_COMMIT}")
if(commit STREQUAL "")
  find_program(git git)
  if(git)
    execute_process(COMMAND ${git} -C ${SOURCE_DIR} rev-parse --short=12 HEAD
                    OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE failed)
    if(failed)
      set(commit "")
    else()
      execute_process(COMMAND ${git} -C ${SOURCE_DIR} diff --quiet HEAD -- RESULT_VARIABLE changed ERROR_QUIET)
      if(changed)
        string(APPEND commit " with changes")
      endif()
    endif()
  endif()
endif()
if(commit STREQUAL "")
  set(commit unknown)
endif()
set(text "// Written by cmake/build_info.cmake at build time (apps/monosl/build_info.h).\nnamespace monosl::cli {\nextern const char* const kGitCommit;\nconst char* const kGitCommit = \"${commit}\";\n}  // namespace monosl::cli\n")
if(EXISTS ${OUTPUT})
  file(READ ${OUTPUT} old)
else()
  set(old "")
endif()
if(NOT old STREQUAL text)
  file(WRITE ${OUTPUT} "${text}")
endif()
