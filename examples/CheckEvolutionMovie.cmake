# Runs TSurfacesEvolveExample into OUTPUT, makes its 2D frames into OUTPUT/tsnake.gif with make_movie.py and checks
# with Pillow that the GIF holds the frames (GIF merges a frame equal to the one before it, so at least 10 and at
# most all) and that the evolution moved (first and last frames differ).
#   cmake -DEXAMPLE=... -DPYTHON=... -DMAKE_MOVIE=.../make_movie.py -DOUTPUT=DIR -P CheckEvolutionMovie.cmake
file(REMOVE_RECURSE "${OUTPUT}")
file(MAKE_DIRECTORY "${OUTPUT}")
execute_process(COMMAND "${EXAMPLE}" "${OUTPUT}" RESULT_VARIABLE result OUTPUT_QUIET)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "TSurfacesEvolveExample exited ${result}")
endif()
file(GLOB frames "${OUTPUT}/tsnake_frames/*.png")
list(LENGTH frames frameCount)
if(frameCount LESS 10)
  message(FATAL_ERROR "only ${frameCount} frames in ${OUTPUT}/tsnake_frames")
endif()
execute_process(COMMAND "${PYTHON}" "${MAKE_MOVIE}" "${OUTPUT}/tsnake_frames" "${OUTPUT}/tsnake.gif"
  RESULT_VARIABLE result ERROR_VARIABLE error)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "make_movie.py exited ${result}: ${error}")
endif()
execute_process(COMMAND "${PYTHON}" -c [=[
import sys
from PIL import Image, ImageChops
movie = Image.open(sys.argv[1])
count = movie.n_frames
movie.seek(0)
first = movie.convert("RGB")
movie.seek(count - 1)
last = movie.convert("RGB")
moved = ImageChops.difference(first, last).getbbox() is not None
print(count, int(moved), first.size[0])
]=] "${OUTPUT}/tsnake.gif" OUTPUT_VARIABLE answer RESULT_VARIABLE result)
string(STRIP "${answer}" answer)
string(REPLACE " " ";" answer_list "${answer}")
list(LENGTH answer_list answer_length)
if(NOT result EQUAL 0 OR NOT answer_length EQUAL 3)
  message(FATAL_ERROR "Pillow could not read ${OUTPUT}/tsnake.gif: '${answer}'")
endif()
list(GET answer_list 0 gifFrames)
list(GET answer_list 1 moved)
list(GET answer_list 2 width)
if(gifFrames LESS 10 OR gifFrames GREATER frameCount OR NOT moved EQUAL 1 OR NOT width EQUAL 512)
  message(FATAL_ERROR "the GIF has ${gifFrames} of ${frameCount} frames, moved ${moved}, width ${width}")
endif()
message(STATUS "the movie holds ${gifFrames} of the ${frameCount} frames of the evolution")
