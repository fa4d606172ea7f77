# SPDX-License-Identifier: GPL-3.0-or-later
# Warnings for ReCoLab's own targets only (never for third-party headers).
function(recolab_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wno-unused-parameter
    # GCC 12 reports false positives in libstdc++ string code at -O3 (GCC bug 105329).
    -Wno-restrict)
  if(RECOLAB_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# ASan + UBSan flags for the sanitizer variant of core and its tests.
set(RECOLAB_SANITIZER_FLAGS -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
