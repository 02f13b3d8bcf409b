#!/usr/bin/env bash
# Installs raildyn and everything it needs on a fresh Debian 12 machine, as root:
# Debian packages (SUNDIALS, Eigen, GoogleTest, compiler, CMake), then the Python package with its
# test dependencies from PyPI. Safe to run again.
set -euo pipefail
cd "$(dirname "$0")/.."

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "tools/setup.sh: run as root (or install sudo)" >&2; exit 1; }
  SUDO="sudo"
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends \
  libsundials-dev libeigen3-dev libgtest-dev g++ cmake make >/dev/null

python3 -m pip install --quiet --disable-pip-version-check ".[test]"
python3 -c "import raildyn; print('raildyn', raildyn.__version__, 'installed')"
