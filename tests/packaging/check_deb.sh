#!/usr/bin/env bash
# check_deb.sh BUILD_DIR REAL_DATA_DIR WITH_GUI(0|1)
# Builds camloc's .deb with cpack from an already built tree, then checks that
#   * Depends names the package of every library the binaries link (dpkg -S);
#   * the binaries, the desktop entry, the icons and the resources are in it;
#   * camloc-cli unpacked into a temporary root (dpkg-deb -x) runs: --version and a render
#     of a real KITTI frame, with the libraries taken from the system.
set -euo pipefail
BUILD=$(cd "$1" && pwd)
REAL=$2
WITH_GUI=${3:-1}
TMP=$(mktemp -d /tmp/camloc-deb-XXXXXX)
trap 'rm -rf "$TMP"' EXIT
fail() { echo "check_deb: FAIL: $*" >&2; exit 1; }

t0=$(date +%s)
cpack --config "$BUILD/CPackConfig.cmake" -B "$TMP/pkg" >"$TMP/cpack.log" 2>&1 ||
  { cat "$TMP/cpack.log"; fail "cpack failed"; }
DEB=$(ls "$TMP"/pkg/*.deb 2>/dev/null | head -1)
[ -n "$DEB" ] || fail "cpack wrote no .deb"
echo "check_deb: built $(basename "$DEB") ($(du -h "$DEB" | cut -f1)) in $(( $(date +%s) - t0 )) s"

# --- metadata -------------------------------------------------------------------------
DEPENDS=$(dpkg-deb -f "$DEB" Depends)
echo "check_deb: Depends: $DEPENDS"
[ "$(dpkg-deb -f "$DEB" Package)" = camloc ] || fail "package name is not camloc"

# --- contents -------------------------------------------------------------------------
dpkg-deb -c "$DEB" | awk '{print $NF}' >"$TMP/contents"
need=(./usr/bin/camloc-cli ./usr/share/applications/camloc.desktop
      ./usr/share/icons/hicolor/scalable/apps/camloc.svg)
if [ "$WITH_GUI" = 1 ]; then need+=(./usr/bin/camloc ./usr/share/icons/hicolor/256x256/apps/camloc.png); fi
for f in "${need[@]}"; do
  grep -qxF -- "$f" "$TMP/contents" || fail "$f is not in the package"
done
SRC=$(grep '^CMAKE_HOME_DIRECTORY' "$BUILD/CMakeCache.txt" | cut -d= -f2)
if [ -n "$SRC" ] && [ -d "$SRC/resources" ] && [ -n "$(ls -A "$SRC/resources")" ]; then
  for f in $(cd "$SRC/resources" && find . -type f | sed 's|^\./||'); do
    grep -qxF -- "./usr/share/camloc/$f" "$TMP/contents" || fail "resource $f is not in the package"
  done
fi

# --- unpack; Depends must be exactly the packages of the libraries the binaries link ----
ROOT="$TMP/root"
dpkg-deb -x "$DEB" "$ROOT"
ldconfig -p >"$TMP/ldcache"
for bin in "$ROOT"/usr/bin/*; do
  for so in $(readelf -d "$bin" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p'); do
    path=$(awk -v so="$so" '$1 == so && /x86-64/ {print $NF; exit}' "$TMP/ldcache")
    [ -n "$path" ] || fail "$(basename "$bin") links $so, which the system does not have"
    pkg=""
    for p in "$path" "$(readlink -f "$path")" "/usr$path" "${path#/usr}"; do
      pkg=$(dpkg -S "$p" 2>/dev/null | sed -n '1s/:.*//p' || true)
      [ -n "$pkg" ] && break
    done
    [ -n "$pkg" ] || fail "no Debian package owns $path ($so)"
    echo "$DEPENDS" | tr ',' '\n' | sed 's/ *(.*//; s/^ *//' >"$TMP/depends"
    grep -qxF -- "$pkg" "$TMP/depends" ||
      fail "$(basename "$bin") links $so from package $pkg, which Depends does not list"
    echo "$pkg" >>"$TMP/linked"
  done
done
for pkg in $(cat "$TMP/depends"); do
  grep -qxF -- "$pkg" "$TMP/linked" || fail "Depends lists $pkg, but no binary links a library of it"
done
echo "check_deb: Depends is exactly the packages of the linked libraries"
if command -v desktop-file-validate >/dev/null; then
  desktop-file-validate "$ROOT/usr/share/applications/camloc.desktop" || fail "desktop entry invalid"
fi

# --- run from the unpacked root ---------------------------------------------------------
CLI="$ROOT/usr/bin/camloc-cli"
version=$("$CLI" --version)
want=$(grep '^CMAKE_PROJECT_VERSION:' "$BUILD/CMakeCache.txt" | cut -d= -f2)
[ "$version" = "camloc $want" ] || fail "camloc-cli --version printed '$version', expected 'camloc $want'"
"$CLI" --help >"$TMP/help"
grep -q "Exit codes" "$TMP/help" || fail "camloc-cli --help does not document exit codes"
if "$CLI" render --help >/dev/null 2>&1; then
  "$CLI" render --map "$REAL/kitti_object/velodyne/000001.bin" --calib "$REAL/kitti_object/calib/000001.txt" \
      --width 1242 --height 375 --out "$TMP/depth.png" --quiet 2>"$TMP/render.err" ||
    fail "camloc-cli render from the package failed: $(cat "$TMP/render.err")"
  [ -s "$TMP/depth.png" ] || fail "render wrote no depth image"
  [ "$(head -c 8 "$TMP/depth.png" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] ||
    fail "render output is not a PNG"
  echo "check_deb: camloc-cli render from the package wrote $(du -b "$TMP/depth.png" | cut -f1) bytes"
else
  echo "check_deb: camloc-cli has no render subcommand in this build; skipped"
fi
# A bad input must give exit code 1 and a message, also from the package.
set +e
"$CLI" render --map "$TMP/none.bin" --calib "$REAL/kitti_object/calib/000001.txt" --width 10 --height 10 \
    --out "$TMP/x.png" 2>"$TMP/err"
rc=$?
set -e
if "$CLI" render --help >/dev/null 2>&1; then
  [ "$rc" = 1 ] || fail "render of a missing map exited $rc, expected 1"
  grep -q "none.bin" "$TMP/err" || fail "error message does not name the missing file"
fi
echo "check_deb: OK in $(( $(date +%s) - t0 )) s"
