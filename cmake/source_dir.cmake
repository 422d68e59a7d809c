# vs_source_dir_definition(SOURCE...): VS_SOURCE_DIR (the checkout's path, for files that find
# the project's own data at run time) on those of SOURCE that name it, and on no other file.
# On a whole target it would put the checkout's path into every object's compiler-cache key, so
# that another checkout of the same code (a clean CI checkout, a worktree) could reuse none of
# them. The files are read when cmake configures: a file that starts naming VS_SOURCE_DIR
# compiles after the next configure (touch a CMakeLists.txt, or add a file).
function(vs_source_dir_definition)
  foreach(source IN LISTS ARGN)
    file(STRINGS "${source}" uses REGEX "VS_SOURCE_DIR" LIMIT_COUNT 1)
    if(uses)
      set_property(SOURCE "${source}" APPEND PROPERTY
                   COMPILE_DEFINITIONS "VS_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")
    endif()
  endforeach()
endfunction()
