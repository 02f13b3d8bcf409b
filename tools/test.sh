#!/usr/bin/env bash
# Installs everything (tools/setup.sh), then runs the whole test suite: the C++ unit tests through
# ctest and the Python tests (with the verification manual) through pytest.
set -euo pipefail
cd "$(dirname "$0")/.."

bash tools/setup.sh
cmake --preset release
cmake --build --preset release
ctest --preset release
python3 -m pytest
