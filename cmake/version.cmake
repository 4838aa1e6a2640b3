# Writes generated/core/version.h at every build (not only at configure), so that the git description in each
# output's meta.json is the tree the binary was built from. configure_file rewrites the header only when its
# text changes, so an unchanged tree recompiles nothing.
# Inputs: SOURCE_DIR, IN, OUT, PROJECT_VERSION, GSO_SIMBODY_BUILD.
execute_process(COMMAND git describe --always --dirty --tags
                WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE GSO_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT GSO_GIT_DESCRIBE)
  set(GSO_GIT_DESCRIBE "unknown")
endif()
configure_file(${IN} ${OUT} @ONLY)
