#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# ReCoLab set-up: installs the Debian packages that are missing (packaging/debian-packages.txt), builds
# (Release, Ninja) and then either starts the workbench or runs the whole test suite.
#
#   bash tools/setup.sh run    # install, build the two programs only (build-app/), start `recolab`
#   bash tools/setup.sh test   # install, build everything the tests need (build/), run every test
#   bash tools/setup.sh build  # install and build what `test` builds, without running the tests
#   bash tools/setup.sh deb    # install, build the application tree (build-app/) and its Debian package
#
# `run` builds recolab and recolab-cli only: no tests, no sanitizer builds, warnings are not errors. `test` and
# `build` build the whole tree with the sanitizer test builds and -Werror (what CI runs). The two use separate
# build directories so switching between them never reconfigures either.
# Environment: BUILD_DIR (default build-app for run, build otherwise), JOBS (default: number of cores),
# CMAKE_ARGS (extra configure arguments).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
mode="${1:-test}"
if [ "$mode" = run ] || [ "$mode" = deb ]; then
  build="${BUILD_DIR:-build-app}"
else
  build="${BUILD_DIR:-build}"
fi
jobs="${JOBS:-$(nproc)}"

install_packages() {
  local wanted missing=()
  wanted=$(grep -v '^\s*#' packaging/debian-packages.txt | awk 'NF{print $1}')
  for p in $wanted; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    echo "== installing ${#missing[@]} Debian package(s): ${missing[*]}"
    local sudo=""
    [ "$(id -u)" -ne 0 ] && sudo="sudo"
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
  fi
}

# The application only: the workbench and the command line.
build_app() {
  echo "== configuring and building the application ($build, $jobs jobs)"
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DRECOLAB_BUILD_TESTS=OFF \
    -DRECOLAB_SANITIZER_TESTS=OFF -DRECOLAB_WERROR=OFF ${CMAKE_ARGS:-}
  cmake --build "$build" -j "$jobs" --target recolab recolab-cli
}

# Everything the test suite needs (sanitizer builds included), warnings as errors.
build_tree() {
  echo "== configuring and building the full tree ($build, $jobs jobs)"
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DRECOLAB_BUILD_TESTS=ON \
    -DRECOLAB_SANITIZER_TESTS=ON -DRECOLAB_WERROR=ON ${CMAKE_ARGS:-}
  cmake --build "$build" -j "$jobs"
}

case "$mode" in
  build)
    install_packages
    build_tree
    ;;
  run)
    install_packages
    build_app
    if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then
      exec "$build/app/recolab" --open "$here/presets/default.json"
    else
      echo "== no display: rendering the workbench under Xvfb to $build/recolab-start.png instead"
      xvfb-run -a -s "-screen 0 1280x800x24" "$build/app/recolab" --open "$here/presets/default.json" \
        --screenshot "$build/recolab-start.png"
      echo "workbench started and rendered: $build/recolab-start.png"
    fi
    ;;
  deb)
    install_packages
    build_app
    cmake --build "$build" -j "$jobs"  # the rest of what the package installs (man pages)
    (cd "$build" && cpack -G DEB)
    deb=$(ls "$build"/recolab_*_amd64.deb | tail -1)
    [[ "$deb" == /* ]] || deb="./$deb"  # apt installs a local file only from a path with a slash
    echo "== package: $deb"
    echo "install it with: apt install $deb"
    ;;
  test)
    install_packages
    build_tree
    echo "== running the test suite"
    export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
    xvfb-run -a -s "-screen 0 1280x800x24" \
      ctest --test-dir "$build" --output-on-failure -j "$jobs" --timeout 900
    ;;
  *)
    echo "usage: bash tools/setup.sh run|test|build|deb" >&2
    exit 2
    ;;
esac
