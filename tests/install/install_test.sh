#!/bin/sh
# Installs the current build into a temporary prefix, moves the prefix elsewhere and runs the installed gso
# from / : it must find its scenes relative to itself and hold no path of the source or build tree.
#   install_test.sh CMAKE BUILD_DIR SOURCE_DIR
set -eu
cmake=$1 build=$2 source=$3
tmp=$(cd "$(mktemp -d "${TMPDIR:-/tmp}/gso-install-test.XXXXXX")" && pwd -P)  # as gso sees its own path
trap 'rm -rf "$tmp"' EXIT
fail() { echo "install test: $*" >&2; exit 1; }

"$cmake" --install "$build" --prefix "$tmp/first" > "$tmp/install.log"
mv "$tmp/first" "$tmp/moved"
p=$tmp/moved
[ -x "$p/bin/gso" ] || fail "no $p/bin/gso"
for scene in "$source"/scenes/*.yaml; do
  [ -f "$p/share/gso/scenes/$(basename "$scene")" ] || fail "$(basename "$scene") is not installed"
done
module=$(find "$p/lib" -name gso-video.so | head -n 1)
[ -n "$module" ] || fail "no gso-video.so (the video module) under $p/lib"
for tree in "$source" "$build"; do
  for f in "$p/bin/gso" "$module"; do
    n=$(grep -c -a -F "$tree" "$f" || true)
    [ "$n" = 0 ] || fail "$f contains '$tree' ($n times)"
  done
done

cd /
"$p/bin/gso" run fig2_barrel --duration 2s --out "$tmp/run" 2> "$tmp/run.log" || { cat "$tmp/run.log"; fail "gso run fig2_barrel failed"; }
[ -f "$tmp/run/meta.json" ] || fail "no meta.json"
grep -q "\"file\": \"$p/share/gso/scenes/fig2_barrel.yaml\"" "$tmp/run/meta.json" || fail "meta.json does not name the installed scene"
rows=$(wc -l < "$tmp/run/trace.csv")
[ "$rows" = 51 ] || fail "trace.csv has $rows lines, expected 50 rows (2 s at fig2_barrel's 25 Hz) and a header"
# The video module, found relative to the moved binary, films the run.
"$p/bin/gso" --version > "$tmp/version.txt" || fail "gso --version failed"
grep -qF "filming: video module $module (found; loaded and checked only to film)" "$tmp/version.txt" ||
  { cat "$tmp/version.txt"; fail "gso --version does not name the installed video module"; }
"$p/bin/gso" render "$tmp/run" --set video.width=64 --set video.height=48 --set video.fps=5 2> "$tmp/render.log" ||
  { cat "$tmp/render.log"; fail "gso render with the installed video module failed"; }
[ -s "$tmp/run/video.mp4" ] || fail "gso render wrote no video.mp4"
"$p/bin/gso" params sphere_sine > "$tmp/params.txt" || fail "gso params sphere_sine failed"
grep -q "robot.type" "$tmp/params.txt" || fail "gso params sphere_sine lists no robot.type"

status=0
"$p/bin/gso" run no_such_scene --out "$tmp/none" 2> "$tmp/missing.log" || status=$?
[ "$status" = 2 ] || fail "a missing scene exited $status, expected 2"
grep -qF "tried '/no_such_scene' and '$p/share/gso/scenes/no_such_scene.yaml'" "$tmp/missing.log" ||
  { cat "$tmp/missing.log"; fail "the missing scene's message does not name the paths tried"; }
status=0
"$p/bin/gso" golden --update 2> "$tmp/golden.log" || status=$?
[ "$status" = 2 ] || fail "gso golden --update exited $status, expected 2"
grep -qF "pass --dir DIR" "$tmp/golden.log" || { cat "$tmp/golden.log"; fail "gso golden --update does not say what to do"; }
# The Python package, from the moved prefix's site directory (Debian's interpreter, as the build found it), with
# the installed video module behind Simulation.render.
site=$(find "$p/lib" -path '*-packages/gso/__init__.py' 2>/dev/null | head -n 1)
if [ -n "$site" ] && [ -x /usr/bin/python3 ]; then
  PYTHONPATH=$(dirname "$(dirname "$site")") /usr/bin/python3 -c "
import gso, sys
r = gso.run('fig2_barrel', duration='2s', out='$tmp/pyrun')  # a bare name, as the command line took it
assert len(r.trace) == 50, len(r.trace)
assert gso.video_module() == '$module', gso.video_module()
with gso.Simulation('$p/share/gso/scenes/sphere_sine.yaml', duration='1s', out='$tmp/pysim',
                    set={'video.width': 64, 'video.height': 48}) as sim:
    assert sim.render().shape == (48, 64, 3)
" 2> "$tmp/python.log" || { cat "$tmp/python.log"; fail "the installed Python package cannot run a scene"; }
  cmp -s "$tmp/pyrun/trace.csv" "$tmp/run/trace.csv" || fail "gso.run and gso run wrote different traces"
fi
echo "install test: the moved prefix runs from /"
