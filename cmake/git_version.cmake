# Writes OUT with the version string (project VERSION plus `git describe` of SOURCE_DIR).
# Run at every build (target viscogas_version), so that provenance never names a stale
# commit; the file is rewritten only when the string changes, so nothing else rebuilds.
execute_process(COMMAND git describe --always --dirty --abbrev=10
                WORKING_DIRECTORY ${SOURCE_DIR} OUTPUT_VARIABLE git
                OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT git)
  set(git "unknown")
endif()
set(text "#define VISCOGAS_VERSION_STRING \"${VERSION} (git ${git})\"\n")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
endif()
if(NOT "${old}" STREQUAL "${text}")
  file(WRITE ${OUT} "${text}")
endif()
