#!/bin/sh
# cli_report_chromium.sh: the report of `osdm compare MESH --report DIR` (data/eight.off,
# the smallest bundled mesh, at the smallest sizes) references only files it wrote and
# opens in headless Chromium without errors:
#  - every src= / href= value in DIR/index.html (img, link, script, a, use) is a file of
#    DIR itself (no scheme, no absolute path, no ..) or an in-page #fragment;
#  - Chromium loads file://DIR/index.html, dumps the DOM and takes a screenshot, exits 0
#    within 60 s, logs no console message (the report has no scripts: any console line is
#    Chromium reporting a page problem) and no failed resource load, and the DOM has the
#    figures table, the images and the SVG plots;
#  - a probe page beside DIR loads the report in an iframe and checks, from inside the
#    browser, that every image loaded and decoded (naturalWidth > 0) and every stylesheet
#    loaded.
# Chromium's own noise in a container (dbus, GPU, sandbox, crashpad) is not matched.
# Exit 77 (reported as skipped by CTest) when no chromium is installed
# (tools/setup.sh installs it). OSDM_CHROMIUM overrides the program; with
# OSDM_CHROMIUM_KEEP=DIR the screenshot, the dumped DOM and Chromium's log are copied there.
# Arguments: $1 the osdm program, $2 the shared meshes directory, $3 the source directory.
OSDM=$1
SRC=$3
CHROMIUM=${OSDM_CHROMIUM:-}
if [ -z "$CHROMIUM" ]; then
    for c in chromium chromium-browser google-chrome; do
        command -v "$c" >/dev/null 2>&1 && { CHROMIUM=$c; break; }
    done
fi
[ -n "$CHROMIUM" ] || { echo "chromium not installed: skipped"; exit 77; }
fail() { echo "FAIL: $*" >&2; exit 1; }
T=$(mktemp -d "${TMPDIR:-/tmp}/osdm_cli_report_chromium.XXXXXX") || exit 1
trap 'rm -rf "$T"' EXIT
R="$T/r"

"$OSDM" compare "$SRC/data/eight.off" --report "$R" --rate 2 --samples 2000 --isolation 1 \
    --edge-points 1 --points 2000 --repeats 1 >"$T/out" 2>"$T/err" ||
    fail "osdm compare --report exited $?: $(cat "$T/err")"
[ -s "$R/index.html" ] || fail "no $R/index.html"

# --- static: every reference names a file the run wrote into DIR
grep -o -i -E "(src|href)[[:space:]]*=[[:space:]]*(\"[^\"]*\"|'[^']*'|[^[:space:]>\"']+)" "$R/index.html" |
    sed -E "s/^[^=]*=[[:space:]]*//; s/^[\"']//; s/[\"']\$//" >"$T/refs"
[ -s "$T/refs" ] || fail "index.html references nothing"
while IFS= read -r ref; do
    case $ref in
    '#'?*) continue ;;
    '' | *:* | /* | *..* | *'\'* | *'?'* | *'#'*) fail "index.html references '$ref': not a file of the report" ;;
    esac
    [ -f "$R/$ref" ] || fail "index.html references '$ref', which the report did not write"
done <"$T/refs"
nimg=$(grep -o -i '<img[[:space:]]' "$R/index.html" | wc -l)
[ "$nimg" -ge 4 ] || fail "index.html has $nimg images, at least 4 expected"

# run_chromium URL ARGS...: headless Chromium on URL, DOM on $T/dom, log on $T/log
run_chromium() {
    url=$1
    shift
    HOME="$T/home" XDG_CONFIG_HOME="$T/home/.config" XDG_CACHE_HOME="$T/home/.cache" \
        timeout 60 "$CHROMIUM" --headless --disable-gpu --no-sandbox --disable-dev-shm-usage \
        --user-data-dir="$T/profile" --no-first-run --no-default-browser-check --disable-extensions \
        --disable-background-networking --enable-logging=stderr --v=0 "$@" --dump-dom "$url" \
        >"$T/dom" 2>"$T/log"
    rc=$?
    [ "$rc" -eq 124 ] && fail "chromium on $url did not finish within 60 s"
    [ "$rc" -eq 0 ] || fail "chromium on $url exited $rc: $(tail -20 "$T/log")"
    # page-level problems only: console messages (errors, uncaught exceptions, CSP and
    # mixed-content reports) and failed loads of the page's resources
    if grep -E 'CONSOLE|Failed to load resource|net::ERR_FILE_NOT_FOUND|net::ERR_ACCESS_DENIED|Not allowed to load local resource' \
        "$T/log" >"$T/page_errors"; then
        fail "chromium reported page errors on $url: $(cat "$T/page_errors")"
    fi
}

# --- the report itself: DOM and screenshot
mkdir -p "$T/home"
run_chromium "file://$R/index.html" --window-size=1200,900 --screenshot="$T/shot.png"
[ -n "${OSDM_CHROMIUM_KEEP:-}" ] && mkdir -p "$OSDM_CHROMIUM_KEEP" &&
    cp "$T/shot.png" "$T/dom" "$T/log" "$OSDM_CHROMIUM_KEEP/"
grep -q '<table' "$T/dom" || fail "the dumped DOM has no table"
grep -q '<svg' "$T/dom" || fail "the dumped DOM has no SVG plot"
[ "$(grep -o -i '<img[[:space:]]' "$T/dom" | wc -l)" -eq "$nimg" ] || fail "the dumped DOM lacks images"
# the screenshot: a PNG of the window's size (IHDR width and height, big-endian)
[ "$(od -A n -t x1 -N 8 "$T/shot.png" | tr -d ' \n')" = 89504e470d0a1a0a ] || fail "the screenshot is not a PNG"
[ "$(od -A n -t u1 -j 16 -N 8 "$T/shot.png" | tr -s ' ' | sed 's/^ //; s/ $//')" = "0 0 4 176 0 0 3 132" ] ||
    fail "the screenshot is not 1200 x 900"

# --- from inside the browser: every image decoded, every stylesheet loaded
cat >"$T/probe.html" <<'EOF'
<!DOCTYPE html><html><head><meta charset="utf-8"><title>probe</title></head><body>
<iframe id="f" src="r/index.html" width="1200" height="900"></iframe>
<script>
window.addEventListener("load", function () {
  var out = [];
  try {
    var d = document.getElementById("f").contentDocument;
    var im = d.images;
    for (var i = 0; i < im.length; i++)
      out.push((im[i].complete && im[i].naturalWidth > 0 ? "IMG-OK " : "IMG-BROKEN ") + im[i].getAttribute("src"));
    var ln = d.querySelectorAll("link[rel~=stylesheet]");
    for (var j = 0; j < ln.length; j++)
      out.push((ln[j].sheet ? "CSS-OK " : "CSS-BROKEN ") + ln[j].getAttribute("href"));
    out.push("IMAGES " + im.length);
  } catch (e) { out.push("PROBE-ERROR " + e); }
  var p = document.createElement("pre");
  p.id = "probe";
  p.textContent = out.join("\n");
  document.body.appendChild(p);
});
</script></body></html>
EOF
run_chromium "file://$T/probe.html" --allow-file-access-from-files
sed -n '/<pre id="probe">/,/<\/pre>/p' "$T/dom" | sed 's/<[^>]*>//g' >"$T/probe"
grep -q "^IMAGES $nimg\$" "$T/probe" || fail "probe: $(cat "$T/probe")"
grep -E 'BROKEN|PROBE-ERROR' "$T/probe" && fail "probe: images or stylesheets that did not load"
exit 0
