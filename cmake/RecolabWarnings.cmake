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

# The sanitizer variants are built as unity builds (RECOLAB_UNITY_SANITIZER, on by default): each target's
# sources compiled as one translation unit, so the headers they share are compiled once under the
# sanitizers' instrumentation instead of once per file. The plain build keeps one unit per file, so every
# source still compiles on its own; the sanitizer build checks that the sources of a target also compile
# together (no two define the same name in their anonymous namespaces), as the clang-tidy lint needs too.
option(RECOLAB_UNITY_SANITIZER "Build the ASan+UBSan test variants as unity builds" ON)
function(recolab_unity target)
  if(RECOLAB_UNITY_SANITIZER)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
    # A class in a named namespace may hold a member of a type from its own file's anonymous namespace;
    # in a unity unit that file is no longer the main file, which GCC warns about.
    target_compile_options(${target} PRIVATE -Wno-subobject-linkage)
  endif()
endfunction()
