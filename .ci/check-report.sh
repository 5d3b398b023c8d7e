#!/usr/bin/env bash
# Opens STUDY_DIR/report/index.html in headless Chromium and fails if any
# <img> on the page is missing or does not decode.
#
#   .ci/check-report.sh STUDY_DIR [SCREENSHOT.png]
#
# How: the page itself has no scripts, so a copy of it with one small
# inline checker script is written beside it (same directory, so every
# relative image link resolves exactly as in the original), loaded with
# `chromium --headless --dump-dom`, and removed. After the load event the
# script lists every <img> whose `complete && naturalWidth > 0` is false
# (missing file, broken PNG) and prints "IMAGES n BROKEN k LIST srcs" into the
# DOM, which this script reads back. It also checks that Chromium saw as
# many images as index.html holds. With a second argument it also saves a
# screenshot of the top of the page (WINDOW=1400,6000 by default).
#
# Needs Debian's chromium (`apt-get install -y chromium`); set CHROMIUM to
# use another binary. Exit 0: all images load; 1: some do not; 2: usage.
set -euo pipefail

if [[ $# -lt 1 || $# -gt 2 ]]; then
    echo "usage: $0 STUDY_DIR [SCREENSHOT.png]" >&2
    exit 2
fi
report_dir="$(cd "$1" && pwd)/report"
page="$report_dir/index.html"
if [[ ! -f "$page" ]]; then
    echo "error: $page does not exist (run \`wetbed report $1\` first)" >&2
    exit 2
fi
chromium="${CHROMIUM:-$(command -v chromium || command -v chromium-browser || true)}"
if [[ -z "$chromium" ]]; then
    echo "error: chromium not found (apt-get install -y chromium, or set CHROMIUM)" >&2
    exit 2
fi

profile="$(mktemp -d)"
probe="$report_dir/.check-images-$$.html"
trap 'rm -rf "$profile" "$probe"' EXIT

checker='<script>
window.addEventListener("load", function () {
  var images = Array.prototype.slice.call(document.images);
  var broken = images.filter(function (i) { return !(i.complete && i.naturalWidth > 0); })
                     .map(function (i) { return i.getAttribute("src"); });
  var out = document.createElement("pre");
  out.id = "wetbed-image-check";
  out.textContent = "IMAGES " + images.length + " BROKEN " + broken.length + " LIST " + broken.join(" ");
  document.body.appendChild(out);
});
</script>'
# Everything before </body>, then the checker (no sed replacement: the
# script's `&&` would be taken for the match).
{ sed '/<\/body>/,$d' "$page"; printf '%s\n' "$checker" '</body></html>'; } > "$probe"

flags=(--headless --no-sandbox --disable-gpu --disable-background-networking
       --disable-component-update --disable-sync --no-first-run
       --user-data-dir="$profile" --virtual-time-budget=20000)
dom="$("$chromium" "${flags[@]}" --dump-dom "file://$probe" 2>/dev/null)"
verdict="$(grep -o 'IMAGES [0-9]* BROKEN [0-9]* LIST[^<]*' <<<"$dom" || true)"
if [[ -z "$verdict" ]]; then
    echo "error: Chromium did not run the image check on $page" >&2
    exit 1
fi
expected="$(grep -o '<img ' "$page" | wc -l)"
read -r _ seen _ broken _ <<<"$verdict"
echo "$page: $seen images, $broken broken (index.html has $expected)"
if [[ "$broken" != 0 ]]; then
    echo "broken images:${verdict#* LIST}" >&2
    exit 1
fi
if [[ "$seen" != "$expected" || "$seen" == 0 ]]; then
    echo "error: Chromium saw $seen images, index.html has $expected" >&2
    exit 1
fi

if [[ $# -eq 2 ]]; then
    "$chromium" "${flags[@]}" --hide-scrollbars --window-size="${WINDOW:-1400,6000}" \
        --screenshot="$(realpath -m "$2")" "file://$page" >/dev/null 2>&1
    echo "screenshot: $2"
fi
