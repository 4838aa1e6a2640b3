# Helpers for embedding text files into C++ sources, in configure scripts and in `cmake -P` scripts alike
# (render/embed_shaders.cmake for the GLSL shaders, src/experiment/CMakeLists.txt for the figures' style).

# gso_raw_string(OUT TEXT DELIMITER WHAT): TEXT as the C++ raw string literal R"DELIMITER(TEXT)DELIMITER";
# fails, naming WHAT, when TEXT holds the literal's closing sequence.
function(gso_raw_string out text delimiter what)
  string(FIND "${text}" ")${delimiter}\"" bad)
  if(NOT bad EQUAL -1)
    message(FATAL_ERROR "${what} contains the raw-string delimiter")
  endif()
  set(${out} "R\"${delimiter}(${text})${delimiter}\"" PARENT_SCOPE)
endfunction()

# gso_write_if_changed(FILE TEXT): writes FILE only when its text changed, so that unrelated rebuilds stay
# incremental (file(CONFIGURE) would do the same but also replace any @NAME@ in the text).
function(gso_write_if_changed file text)
  set(old "")
  if(EXISTS ${file})
    file(READ ${file} old)
  endif()
  if(NOT "${old}" STREQUAL "${text}")
    file(WRITE ${file} "${text}")
  endif()
endfunction()
