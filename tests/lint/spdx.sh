#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Every source file carries its SPDX-License-Identifier line (fix with: bash tools/spdx-headers.sh).
set -euo pipefail
exec bash "${RECOLAB_SOURCE_DIR:?RECOLAB_SOURCE_DIR must point at the source tree}/tools/spdx-headers.sh" --check
