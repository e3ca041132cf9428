#!/usr/bin/env bash
# The README's test command: set everything up, then run the whole test suite.
#   bash scripts/run_tests.sh [pytest args...]
# Each run picks its own ROS_DOMAIN_ID (test/conftest.py) and keeps DDS on localhost.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$ROOT/scripts/setup.sh"
set +u; source "$ROOT/scripts/env.sh"; set -u
cd "$ROOT"
status=0
python -m pytest "$@" || status=$?
if [[ $status -eq 5 ]]; then
    echo "[tests] FAILED: pytest collected no test" >&2
    exit 1
fi
exit $status
