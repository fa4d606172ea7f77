#!/usr/bin/env bash
# ReCoLab set-up: installs the Debian packages that are missing (packaging/debian-packages.txt), builds
# (Release, Ninja) and then either starts the workbench or runs the whole test suite.
#
#   bash tools/setup.sh run    # install, build, start `recolab` on the default experiment
#   bash tools/setup.sh test   # install, build, run every test (ctest, GUI tests under Xvfb)
#   bash tools/setup.sh build  # install and build only
#
# Environment: BUILD_DIR (default build), JOBS (default: number of cores).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
mode="${1:-test}"
build="${BUILD_DIR:-build}"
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

build_tree() {
  echo "== configuring and building ($build, $jobs jobs)"
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release ${CMAKE_ARGS:-}
  cmake --build "$build" -j "$jobs"
}

case "$mode" in
  build)
    install_packages
    build_tree
    ;;
  run)
    install_packages
    build_tree
    if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then
      exec "$build/app/recolab" --open "$here/presets/default.json"
    else
      echo "== no display: rendering the workbench under Xvfb to $build/recolab-start.png instead"
      xvfb-run -a -s "-screen 0 1280x800x24" "$build/app/recolab" --open "$here/presets/default.json" \
        --screenshot "$build/recolab-start.png"
      echo "workbench started and rendered: $build/recolab-start.png"
    fi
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
    echo "usage: bash tools/setup.sh run|test|build" >&2
    exit 2
    ;;
esac
