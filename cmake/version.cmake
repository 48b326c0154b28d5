# Writes version.hpp with the project version and the git commit of the source tree, so that
# every record says which build wrote it (0.1.0+g<commit>, ".dirty" for uncommitted changes;
# "+unknown" outside a git checkout). Run at configure time and again at every build; the
# header is rewritten only when the text changes, so an unchanged commit rebuilds nothing.
# Inputs: SOURCE_DIR, INPUT, OUTPUT, PROJECT_VERSION.
find_package(Git QUIET)
set(FLOWARREST_BUILD_ID "unknown")
if(GIT_FOUND)
    execute_process(COMMAND "${GIT_EXECUTABLE}" -C "${SOURCE_DIR}" describe --always --dirty=.dirty --abbrev=12 --exclude=*
                    OUTPUT_VARIABLE described RESULT_VARIABLE failed ERROR_QUIET
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
    if(NOT failed AND described)
        set(FLOWARREST_BUILD_ID "g${described}")
    endif()
endif()
set(FLOWARREST_FULL_VERSION "${PROJECT_VERSION}+${FLOWARREST_BUILD_ID}")
configure_file("${INPUT}" "${OUTPUT}" @ONLY)
