#!/usr/bin/env bash
# Configures and builds edgetrack into build/ (executables in build/bin/).
set -euo pipefail
cd "$(dirname "$0")/.."
"./scripts/setup.sh"
JOBS=${JOBS:-$(nproc)}
generator=()
if command -v ninja >/dev/null 2>&1 && [ ! -f build/Makefile ]; then generator=(-G Ninja); fi
cmake -S . -B build "${generator[@]}" -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-Release}" >/dev/null
cmake --build build -j "$JOBS"
