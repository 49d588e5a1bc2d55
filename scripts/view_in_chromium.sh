#!/usr/bin/env bash
# A `mavex view` page in Debian's headless Chromium with software WebGL (SwiftShader): the
# README's screenshot and the browser test (tests/integration/view_cli_test.cpp) both use it.
#   scripts/view_in_chromium.sh screenshot PAGE.html OUT.png [SECONDS] [WIDTHxHEIGHT]
#       the page at SECONDS of simulated time (default: the end), 1400x900 by default
#   scripts/view_in_chromium.sh selftest PAGE.html [WIDTHxHEIGHT]
#       prints the page's self-check (JSON; docs/viewer.md), 1280x800 by default
set -euo pipefail
usage() { echo "usage: $0 screenshot PAGE.html OUT.png [SECONDS] [WxH] | selftest PAGE.html [WxH]" >&2; exit 2; }
[ $# -ge 2 ] || usage
mode="$1"
[ -f "$2" ] || { echo "$0: $2: no such page" >&2; exit 2; }
page="$(realpath "$2")"
chromium="$(command -v chromium || command -v chromium-browser)" || {
  echo "$0: chromium is not installed (scripts/setup.sh test installs it)" >&2
  exit 1
}
profile="$(mktemp -d /tmp/mavex_chromium.XXXXXX)"  # one profile a call: calls may run side by side
trap 'rm -rf "$profile"' EXIT
flags=(--headless --no-sandbox --use-angle=swiftshader --enable-unsafe-swiftshader --hide-scrollbars
       --no-first-run --disable-extensions --user-data-dir="$profile")
case "$mode" in
  screenshot)
    [ $# -ge 3 ] || usage
    out="$(realpath -m "$3")"
    at="${4:-}"
    size="${5:-1400x900}"
    hash=""
    [ -n "$at" ] && hash="#t=$at"
    timeout 300 "$chromium" "${flags[@]}" --window-size="${size/x/,}" --virtual-time-budget=10000 --screenshot="$out" \
      "file://$page$hash" > /dev/null 2>&1
    [ -s "$out" ] || { echo "$0: chromium wrote no screenshot" >&2; exit 1; }
    echo "$out"
    ;;
  selftest)
    size="${3:-1280x800}"
    dom="$(timeout 300 "$chromium" "${flags[@]}" --window-size="${size/x/,}" --dump-dom "file://$page#selftest" 2> /dev/null)"
    json="$(printf '%s' "$dom" | sed -n 's/.*<pre id="mavex-selftest">\([^<]*\)<\/pre>.*/\1/p')"
    [ -n "$json" ] || { echo "$0: the page wrote no self-check (a script error?)" >&2; exit 1; }
    printf '%s\n' "$json"
    ;;
  *) usage ;;
esac
