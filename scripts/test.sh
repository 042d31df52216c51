#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test. Exit code 0 = all passed.
set -euo pipefail
cd "$(dirname "$0")/.."
"./scripts/build.sh"
ctest --test-dir build --output-on-failure -j "${JOBS:-$(nproc)}"
# The same again under AddressSanitizer + UndefinedBehaviorSanitizer, and a
# short libFuzzer run over the kept corpus (docs/hardening.md).
"./scripts/test_sanitize.sh"
