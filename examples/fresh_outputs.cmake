# Removes the folders an earlier ctest run of the example tests left in DIR (cmake -DDIR=...
# -P this file): those named example_*. The examples refuse to write over a finished run's
# results, so each ctest run starts from none of them, as a fresh checkout's does.
file(GLOB leftovers LIST_DIRECTORIES true "${DIR}/example_*")
foreach(leftover IN LISTS leftovers)
  if(IS_DIRECTORY "${leftover}")
    file(REMOVE_RECURSE "${leftover}")
  endif()
endforeach()
