# SPDX-License-Identifier: GPL-3.0-or-later
# Warnings for ReCoLab's own targets only (never for third-party headers).
function(recolab_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wno-unused-parameter
    # GCC 12 reports false positives in libstdc++ string code at -O3 (GCC bugs 105329 and 105651: a literal
    # plus a std::string, inlined, "exceeds maximum object size"); which inlining trips them depends on the
    # order the headers arrive in, so they come and go with the precompiled headers. Out-of-bounds accesses
    # are what the ASan+UBSan test builds catch.
    -Wno-restrict -Wno-stringop-overflow -Wno-array-bounds)
  if(RECOLAB_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# ASan + UBSan flags for the sanitizer variant of core and its tests.
set(RECOLAB_SANITIZER_FLAGS -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
