#==========================================================================
# tsurfaces-batch (docs/command-line.md, "Cohorts: tsurfaces-batch"): a Python program that runs a manifest of
# `tsurfaces segment` cases as Dask tasks. It needs Debian's python3-distributed at run time, nothing to build:
# the script is copied to build/tools/batch/tsurfaces-batch, where it finds build/tools/tsurfaces/tsurfaces, and
# installed as bin/tsurfaces-batch beside bin/tsurfaces.
#==========================================================================
set(_tsurfaces_batch_source ${CMAKE_CURRENT_SOURCE_DIR}/tsurfaces_batch.py)
set(_tsurfaces_batch_copy ${CMAKE_CURRENT_BINARY_DIR}/tsurfaces-batch)
add_custom_command(OUTPUT ${_tsurfaces_batch_copy}
  COMMAND ${CMAKE_COMMAND} -E copy ${_tsurfaces_batch_source} ${_tsurfaces_batch_copy}
  DEPENDS ${_tsurfaces_batch_source}
  COMMENT "Copying tsurfaces-batch into the build tree"
  VERBATIM)
add_custom_target(tsurfaces-batch ALL DEPENDS ${_tsurfaces_batch_copy})
install(PROGRAMS ${_tsurfaces_batch_source} DESTINATION bin RENAME tsurfaces-batch)
