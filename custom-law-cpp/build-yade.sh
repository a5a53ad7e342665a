#!/bin/bash
# Build YADE 2025.2.0 with this project's plugin compiled in, and install it
# into the clone (ROOT/.yade/install).  Idempotent and cached:
#   * the verified upstream tarball lives in a machine-level cache
#     (COHESIVE_CACHE, default /var/cache/cohesive-powders);
#   * every object goes through ccache (same cache dir), with CCACHE_BASEDIR set
#     to the clone's root, so a fresh clone on the same machine rebuilds from
#     cache hits in minutes;
#   * inside one clone, make rebuilds only what changed: editing a plugin file
#     recompiles libpkg_cohesive.so alone and relinks.
# The plugin sources (custom-law-cpp/*.hpp, *.cpp) are copied into YADE's tree as
# pkg/cohesive/, which YADE's CMake turns into libpkg_cohesive.so; only files
# whose content changed are copied, so timestamps of the others are kept.
#
# usage: build-yade.sh            (from anywhere inside the clone)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/.." && pwd)
cache=${COHESIVE_CACHE:-/var/cache/cohesive-powders}
work="$root/.yade"
src="$work/src"
build="$work/build"
prefix="$work/install"
jobs=${JOBS:-$(nproc)}

# YADE's CMake probes Python through PATH: keep pyenv's shims out of it, so that
# YADE and the analysis share Debian's /usr/bin/python3.
PATH=$(echo "$PATH" | tr ':' '\n' | grep -v pyenv | paste -sd:)
export PATH
export CCACHE_DIR="$cache/ccache" CCACHE_BASEDIR="$root" CCACHE_NOHASHDIR=1 CCACHE_MAXSIZE=${CCACHE_MAXSIZE:-8G}

tarball=$("$here/fetch-yade-source.sh" "$cache")
if [ ! -f "$src/.extracted" ]; then
    rm -rf "$src"; mkdir -p "$src"
    tar xjf "$tarball" -C "$src" --strip-components=1
    touch "$src/.extracted"
fi

# Sync the plugin into pkg/cohesive (content-compare, delete stale files).
plugin="$src/pkg/cohesive"
mkdir -p "$plugin"
shopt -s nullglob
for f in "$here"/*.hpp "$here"/*.cpp; do
    b=$(basename "$f")
    cmp -s "$f" "$plugin/$b" || cp "$f" "$plugin/$b"
done
for f in "$plugin"/*; do
    [ -e "$here/$(basename "$f")" ] || rm -f "$f"
done
cpps=("$plugin"/*.cpp)
[ ${#cpps[@]} -gt 0 ] || rmdir "$plugin"   # CMake refuses a library without sources

# Only what the study needs: OpenMP and the logger; no GUI, VTK, CGAL, flow, MPI...
flags=(
    -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_CXX_COMPILER_LAUNCHER=ccache
    -DCMAKE_INSTALL_PREFIX="$prefix"
    -DNOSUFFIX=ON
    -DDISABLE_ALL=ON -DENABLE_OPENMP=ON -DENABLE_LOGGER=ON
    -DENABLE_MULTI_REAL_HP=OFF -DENABLE_COMPLEX_MP=OFF
    -DPYTHON_VERSION=3.11 -DPYTHON_EXECUTABLE=/usr/bin/python3
)
mkdir -p "$build"
t0=$(date +%s)
# Configure every time: cheap, and it picks up added or removed plugin files.
(cd "$build" && cmake "$src" "${flags[@]}" > "$work/cmake.log" 2>&1) \
    || { tail -30 "$work/cmake.log" >&2; echo "build-yade: cmake failed, see $work/cmake.log" >&2; exit 1; }
# Install into a staging copy, then move each file that changed into the prefix by a rename: a run of the
# installed YADE keeps the (unlinked) libraries it has loaded, where an install in place would rewrite the
# pages it is executing (CMake writes over an installed file), so a rebuild is safe while studies run.
stage="$work/stage"
(cd "$build" && make -j"$jobs" install DESTDIR="$stage" > "$work/make.log" 2>&1) \
    || { grep -B2 -A12 -m3 "error" "$work/make.log" >&2 || tail -40 "$work/make.log" >&2;
         echo "build-yade: make failed, see $work/make.log" >&2; exit 1; }
moved=0
while IFS= read -r -d '' f; do
    from="$stage$prefix/$f" to="$prefix/$f"
    if [ -L "$from" ]; then [ -L "$to" ] && [ "$(readlink "$from")" = "$(readlink "$to")" ] && continue
    else cmp -s "$from" "$to" && continue; fi
    mkdir -p "$(dirname "$to")"
    cp -a "$from" "$to.new.$$" && mv -f "$to.new.$$" "$to"
    moved=$((moved + 1))
done < <(cd "$stage$prefix" && find . \( -type f -o -type l \) -printf '%P\0')
echo "build-yade: $moved installed files changed" >&2
# Stamp the install with its plugin's provenance, which the study records beside every stage: the revision
# of the clone it was built from ('+dirty' if custom-law-cpp differed from it) and the hash of the plugin
# sources compiled in (sha256 of custom-law-cpp/*.cpp and *.hpp concatenated in C-locale name order), which
# the study compares with the sources of the tree it runs from.
rev=$(git -C "$root" rev-parse --short=12 HEAD 2>/dev/null || echo unknown)
git -C "$root" diff --quiet HEAD -- custom-law-cpp 2>/dev/null || rev="$rev+dirty"
sources=$(cd "$here" && ls *.cpp *.hpp | LC_ALL=C sort)
sha=$(cd "$here" && cat $sources | sha256sum | cut -c1-16)
mkdir -p "$prefix/share"
printf '%s %s\n' "$rev" "$sha" > "$prefix/share/cohesive-plugin-build.new" && mv -f "$prefix/share/cohesive-plugin-build.new" "$prefix/share/cohesive-plugin-build"
echo "build-yade: YADE with plugin installed in $prefix ($(( $(date +%s) - t0 )) s)" >&2
ccache -s 2>/dev/null | grep -iE "hits|misses" | head -3 >&2 || true
