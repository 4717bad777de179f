#!/usr/bin/env bash
# Installs the build into a staging root (DESTDIR), moves the installed tree somewhere else, and
# runs the main job from there with no environment pointing at the data: the executable must
# find its share/trackride/ from its own place. Then the data overrides and the Debian package.
# Usage: install_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
unset TRACKRIDE_DATA

DESTDIR="$tmp/stage" cmake --install "$build" --prefix /opt/trackride > "$tmp/install.log"
mv "$tmp/stage/opt/trackride" "$tmp/moved"
exe="$tmp/moved/bin/trackride"
for kind in criteria classes references vehicles; do
  ls "$tmp/moved/share/trackride/$kind/"*.toml > /dev/null
done

# The main job from the moved tree gives the same table as the build tree's executable.
sample="$src/samples/ellington-main-arterial"
"$exe" process "$sample" --out "$tmp/moved-out" --quiet > /dev/null
"$build/app/trackride" process "$sample" --out "$tmp/build-out" --quiet > /dev/null
cmp "$tmp/moved-out/speeds.csv" "$tmp/build-out/speeds.csv"
cmp "$tmp/moved-out/4-fit/fits.json" "$tmp/build-out/4-fit/fits.json"

# TRACKRIDE_DATA and --data-dir override the search; a folder without the data is exit 2.
mkdir "$tmp/empty"
set +e
TRACKRIDE_DATA="$tmp/empty" "$exe" speeds --class two_axle_car --input vertical_profile:5e-8:4 > "$tmp/err" 2>&1
rc=$?
set -e
[ "$rc" -eq 2 ] || { echo "TRACKRIDE_DATA without data: exit $rc"; cat "$tmp/err"; exit 1; }
grep -q "TRACKRIDE_DATA" "$tmp/err"
"$exe" speeds --class two_axle_car --input vertical_profile:5e-8:4 --data-dir "$tmp/moved/share/trackride" > /dev/null

# The Debian package declares the libraries the executable needs.
(cd "$build" && cpack -G DEB -B "$tmp/pkg" > "$tmp/cpack.log" 2>&1) || { cat "$tmp/cpack.log"; exit 1; }
deb=$(ls "$tmp/pkg"/*.deb)
depends=$(dpkg-deb -f "$deb" Depends)
for lib in libfftw3 libboost-program-options libssl libtomlplusplus libhdf5; do
  case "$depends" in *"$lib"*) ;; *) echo "Depends lacks $lib: $depends"; exit 1 ;; esac
done
dpkg-deb -c "$deb" > "$tmp/contents"
grep -q "usr/share/trackride/criteria/iso2631_fdp.toml" "$tmp/contents"
grep -q "usr/bin/trackride" "$tmp/contents"
echo "install test passed: moved tree ran the main job; package depends: $depends"
