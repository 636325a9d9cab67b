# Writes OUT, the C++ source with what the build is made of (common/provenance.h): the
# version, the git commit of SOURCE_DIR ("unknown" outside a checkout, "-modified" when tracked
# files differ from it) and the build type.  Run at every build; OUT is rewritten only when its
# text changes, so an unchanged checkout recompiles nothing.
execute_process(COMMAND git -C "${SOURCE_DIR}" rev-parse HEAD
                OUTPUT_VARIABLE GRANSCALE_COMMIT RESULT_VARIABLE status
                OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT status EQUAL 0 OR GRANSCALE_COMMIT STREQUAL "")
  set(GRANSCALE_COMMIT "unknown")
else()
  execute_process(COMMAND git -C "${SOURCE_DIR}" status --porcelain --untracked-files=no
                  OUTPUT_VARIABLE changes RESULT_VARIABLE status
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(status EQUAL 0 AND NOT changes STREQUAL "")
    set(GRANSCALE_COMMIT "${GRANSCALE_COMMIT}-modified")
  endif()
endif()
set(GRANSCALE_VERSION "${VERSION}")
set(GRANSCALE_BUILD_TYPE "${BUILD_TYPE}")
configure_file("${SOURCE_DIR}/common/build_info.cc.in" "${OUT}" @ONLY)
