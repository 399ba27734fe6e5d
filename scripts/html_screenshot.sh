#!/usr/bin/env bash
# A PNG of a `pgcd-run --html` page, taken with headless Chromium (apt-get install chromium).
#
#   scripts/html_screenshot.sh PAGE.html OUT.png [T] [WIDTH,HEIGHT]
#
# T: the run's time to show (the page's #t=T; default its first frame). The page draws its first frame
# while it loads; --virtual-time-budget lets it finish before the picture is taken.
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: $0 PAGE.html OUT.png [T] [WIDTH,HEIGHT]" >&2
  exit 2
fi
page=$(realpath "$1")
out=$(realpath -m "$2")
time=${3:-}
size=${4:-1200,760}
browser=$(command -v chromium || command -v chromium-browser || command -v google-chrome || true)
if [ -z "$browser" ]; then
  echo "$0: no chromium found (apt-get install -y chromium)" >&2
  exit 2
fi
url="file://$page"
if [ -n "$time" ]; then url="$url#t=$time"; fi
profile=$(mktemp -d)
trap 'rm -rf "$profile"' EXIT
# --no-sandbox: Chromium refuses to run as root without it (containers).
"$browser" --headless --no-sandbox --disable-gpu --hide-scrollbars --no-first-run --user-data-dir="$profile" \
  --virtual-time-budget=2000 --window-size="$size" --screenshot="$out" "$url" >/dev/null 2>&1
if [ ! -s "$out" ]; then
  echo "$0: no screenshot written to $out" >&2
  exit 1
fi
echo "$out"
