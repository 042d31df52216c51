#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test. Exit code 0 = all passed.
set -euo pipefail
cd "$(dirname "$0")/.."
"./scripts/build.sh"
ctest --test-dir build --output-on-failure -j "${JOBS:-$(nproc)}"
