# Warnings and sanitizers are applied per target, never globally.
function(itmnav_target_defaults target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(ITMNAV_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(ITMNAV_FUZZ)  # the libraries carry coverage for libFuzzer, and the sanitizers
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                                              -fno-sanitize-recover=undefined)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
  endif()
  if(ITMNAV_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer
                                              -fno-sanitize-recover=undefined)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
  # The sanitizers' and libFuzzer's reports need file and line, not variables: line tables only
  # (after the build type's -g, so they win), unless ITMNAV_FULL_DEBUG_INFO.
  if((ITMNAV_SANITIZE OR ITMNAV_FUZZ) AND NOT ITMNAV_FULL_DEBUG_INFO)
    if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
      target_compile_options(${target} PRIVATE -gline-tables-only)
    else()
      target_compile_options(${target} PRIVATE -g1)
    endif()
  endif()
endfunction()
