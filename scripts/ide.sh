#!/usr/bin/env bash
# Command (a) of the README: install, build and open the IDE on an example.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
exec ./build/app/ide/acumen "${1:-examples/quadcopter.acm}"
