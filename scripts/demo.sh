#!/usr/bin/env bash
# One command for the demo on a fresh Debian 12 machine: installs what is missing, builds, and
# runs `ahqp demo` (output in ./ahqp-demo/).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/install-deps.sh"
bash "$root/scripts/build.sh"
"$root/build/ahqp" demo "$@"
