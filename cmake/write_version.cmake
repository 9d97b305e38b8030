# Writes OUTPUT from cmake/version.cpp.in with FLAPIR_VERSION and the git commit of SOURCE_DIR
# (run at every build; the file changes only when the commit or the version does).
execute_process(COMMAND git -C "${SOURCE_DIR}" rev-parse --short=12 HEAD
                OUTPUT_VARIABLE FLAPIR_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE
                RESULT_VARIABLE not_git ERROR_QUIET)
if(not_git OR FLAPIR_COMMIT STREQUAL "")
  set(FLAPIR_COMMIT "unknown")
else()
  execute_process(COMMAND git -C "${SOURCE_DIR}" status --porcelain --untracked-files=no
                  OUTPUT_VARIABLE changes ERROR_QUIET)
  if(NOT changes STREQUAL "")
    set(FLAPIR_COMMIT "${FLAPIR_COMMIT}-modified")
  endif()
endif()
configure_file("${SOURCE_DIR}/cmake/version.cpp.in" "${OUTPUT}.new" @ONLY)
file(COPY_FILE "${OUTPUT}.new" "${OUTPUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUTPUT}.new")
