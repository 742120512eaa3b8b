#!/usr/bin/env bash
# ctest ConsoleBrowser: the console's end-to-end test (console_e2e.cjs) in Debian's chromium.
# Usage: console_test.sh ITMNAV_BINARY NODE_MODULES
# Exit 77 (ctest: skipped, with the reason printed) when node, chromium or playwright-core is missing.
set -euo pipefail
itmnav="$(realpath "$1")"
modules="$2"
command -v node > /dev/null || { echo "SKIPPED: node not installed (scripts/install-deps.sh installs nodejs and npm)"; exit 77; }
[[ -x "${CHROMIUM:-/usr/bin/chromium}" ]] || { echo "SKIPPED: ${CHROMIUM:-/usr/bin/chromium} not installed (scripts/install-deps.sh installs chromium)"; exit 77; }
[[ -d "$modules/playwright-core" ]] || { echo "SKIPPED: $modules/playwright-core missing (the build's npm ci installs it)"; exit 77; }
work="$(mktemp -d /tmp/itmnav-console.XXXXXX)"
trap 'rm -rf "$work"' EXIT
node "$(dirname "$0")/console_e2e.cjs" "$itmnav" "$work" "$modules"
