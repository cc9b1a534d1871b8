#!/usr/bin/env bash
# screenshot.sh -- render a local HTML page (e.g. an autobal report) to PNG
# with headless Chromium, offline: a throw-away profile, no background
# networking, no component updates, so the picture shows only the page.
#
# usage: scripts/screenshot.sh page.html out.png [width height]
#        width x height is the browser window in CSS px (default 1200 x 1600);
#        content below the window height is cut off, so pass a tall window
#        for long pages.
set -euo pipefail

if [[ $# -lt 2 || $# -gt 4 ]]; then
  echo "usage: $0 page.html out.png [width height]" >&2
  exit 2
fi
page=$1 out=$2 width=${3:-1200} height=${4:-1600}
chromium=${CHROMIUM:-/usr/bin/chromium}

[[ -r $page ]] || { echo "$0: cannot read $page" >&2; exit 1; }
[[ $width =~ ^[0-9]+$ && $height =~ ^[0-9]+$ ]] || { echo "$0: width and height must be integers" >&2; exit 2; }
[[ -x $chromium ]] || { echo "$0: $chromium not found (set CHROMIUM)" >&2; exit 1; }

page_abs=$(realpath -- "$page")
out_abs=$(realpath -m -- "$out")
# file:// URL: escape the characters that would end or alter the path.
url=$(printf '%s' "$page_abs" | sed -e 's/%/%25/g' -e 's/ /%20/g' -e 's/#/%23/g' -e 's/?/%3F/g')

profile=$(mktemp -d)
log=$(mktemp)
trap 'rm -rf -- "$profile" "$log"' EXIT
rm -f -- "$out_abs"

# Chromium is chatty on stderr even when it works: keep its log for failures.
if ! timeout 120 "$chromium" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync \
    --hide-scrollbars --user-data-dir="$profile" --screenshot="$out_abs" \
    --window-size="$width,$height" "file://$url" >"$log" 2>&1 || [[ ! -s $out_abs ]]; then
  cat -- "$log" >&2
  echo "$0: chromium did not write $out_abs" >&2
  exit 1
fi
echo "$out_abs"
