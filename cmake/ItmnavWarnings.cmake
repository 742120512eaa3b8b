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
  # The sanitizers' and libFuzzer's reports need file and line, not variables: line tables only,
  # and -O1 under ASan/UBSan (ASan's own advice), after the build type's flags so that they win.
  # A build of the whole suite under ASan took 23 minutes of CI's 46 with -O2 -g. OFF keeps the
  # build type's flags.
  if((ITMNAV_SANITIZE OR ITMNAV_FUZZ) AND ITMNAV_SANITIZER_FAST_BUILD)
    if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
      target_compile_options(${target} PRIVATE -gline-tables-only)
    else()
      target_compile_options(${target} PRIVATE -g1)
    endif()
    # Not core, spatial and terrain: the decimation's tests check whole scans by brute force
    # through them, and at -O1 one of those took 382 s under ASan against 121 s (its limit is 600);
    # their few files gain little compile time.
    if(ITMNAV_SANITIZE AND NOT target MATCHES "^itmnav_(core|spatial|terrain)$")
      target_compile_options(${target} PRIVATE -O1)
    endif()
  endif()
endfunction()
