#!/usr/bin/env bash
# Regenerate the instance catalogue (every file except instances/bench/) from
# robustcheck/catalogue/manifest.py. Each file also records, in its graph
# attribute 'generator', the single `robustcheck generate` command for its graph.
set -euo pipefail
cd "$(dirname "$0")/.."
exec python -m robustcheck generate catalogue -o instances --force "$@"
