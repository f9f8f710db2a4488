#!/usr/bin/env bash
# A PNG of an audit report as a browser shows it (Debian's Chromium, headless, offline):
#   scripts/screenshot_report.sh demo_output/report.html build/screenshots/report.png [height_px]
# Chromium is not needed by the plugin or the tests: apt-get install chromium for this.
set -euo pipefail
report="$(realpath "$1")"
out="${2:-build/screenshots/report.png}"
height="${3:-4000}"
browser="$(command -v chromium || command -v chromium-browser || true)"
if [ -z "$browser" ]; then
    echo "screenshot_report: Chromium is not installed (apt-get install chromium)" >&2
    exit 2
fi
mkdir -p "$(dirname "$out")"
profile="$(mktemp -d)"
trap 'rm -rf "$profile"' EXIT
# the flags keep Chromium off the network (the report needs none) and quiet as root
"$browser" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync \
    --user-data-dir="$profile" --hide-scrollbars --window-size=1200,"$height" \
    --screenshot="$(realpath -m "$out")" "file://$report" >/dev/null 2>&1
echo "$out"
