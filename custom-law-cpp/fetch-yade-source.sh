#!/bin/bash
# Obtain the upstream tarball of Debian's source package yade 2025.2.0 through
# apt's configured archive (the trixie source index), verify its sha256 and
# leave it in the machine-level cache.  No download host is written here: the
# archive URI is read from this machine's own apt configuration.
#
# usage: fetch-yade-source.sh CACHE_DIR   -> prints the tarball's path
set -euo pipefail
YADE_VERSION=2025.2.0
YADE_SHA256=42702372251bf5e8f07a364bdf30533a1318947e4db90435b1f89293dc029156
cache=${1:?cache dir}
tarball="$cache/yade_${YADE_VERSION}.orig.tar.bz2"
mkdir -p "$cache"
if [ -f "$tarball" ] && echo "$YADE_SHA256  $tarball" | sha256sum -c --status; then
    echo "$tarball"; exit 0
fi

# The Debian archive this machine's apt already uses (first 'URIs:' of a deb822
# source naming a bookworm suite, or the first 'deb' line of sources.list).
uri=$(awk '/^URIs:/ {u=$2} /^Suites:.*bookworm( |$)/ && u {print u; exit}' \
        /etc/apt/sources.list.d/*.sources 2>/dev/null || true)
if [ -z "$uri" ]; then
    uri=$(awk '$1=="deb" && $0 ~ /bookworm/ {for(i=2;i<=NF;i++) if ($i ~ /:\/\//) {print $i; exit}}' \
            /etc/apt/sources.list 2>/dev/null || true)
fi
[ -n "$uri" ] || { echo "fetch-yade-source: no Debian archive found in apt's configuration" >&2; exit 1; }

srcfile=/etc/apt/sources.list.d/cohesive-powders-trixie-src.sources
if [ ! -f "$srcfile" ]; then
    cat > "$srcfile" <<SRC
# Added by cohesive-powders: the trixie source index, for yade's upstream tarball only.
Types: deb-src
URIs: $uri
Suites: trixie
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
SRC
    apt-get update -qq >&2
fi

url=$({ apt-get source --print-uris -qq yade/trixie 2>/dev/null || true; } \
      | tr -d "'" | awk -v f="yade_${YADE_VERSION}.orig.tar.bz2" '$2==f {print $1}')
[ -n "$url" ] || { echo "fetch-yade-source: apt's trixie source index has no yade_${YADE_VERSION}.orig.tar.bz2" >&2; exit 1; }
/usr/lib/apt/apt-helper download-file "$url" "$tarball.part" "SHA256:$YADE_SHA256" >&2
mv "$tarball.part" "$tarball"
echo "$YADE_SHA256  $tarball" | sha256sum -c --status
echo "$tarball"
