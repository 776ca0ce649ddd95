# deb12-minbase.sh - sourced by scripts/test-container.sh and scripts/test-bare-debian.sh.
# deb12_minbase DIR: makes the podman image localhost/deb12-minbase:latest, a Debian 12 minbase root file
# system from the apt mirror this machine uses (no container registry), unless it exists; the debootstrap
# tarball is cached in DIR. Needs podman and debootstrap.
deb12_minbase() {
  local dir=$1 mirror
  podman image exists localhost/deb12-minbase:latest && return 0
  if [ ! -s "$dir/deb12-minbase.tar" ]; then
    mirror=$(awk '/^URIs:/{print $2; exit}' /etc/apt/sources.list.d/debian.sources 2>/dev/null || true)
    [ -n "$mirror" ] || mirror=$(awk '$1=="deb"{print $2; exit}' /etc/apt/sources.list)
    echo "deb12-minbase: debootstrap bookworm minbase from $mirror" >&2
    rm -rf "$dir/rootfs"
    debootstrap --variant=minbase bookworm "$dir/rootfs" "$mirror" > "$dir/debootstrap.log" 2>&1
    rm -rf "$dir/rootfs"/var/cache/apt/archives/*.deb "$dir/rootfs"/var/lib/apt/lists/*
    tar -C "$dir/rootfs" --numeric-owner -cf "$dir/deb12-minbase.tar" .
    rm -rf "$dir/rootfs"
  fi
  podman import "$dir/deb12-minbase.tar" localhost/deb12-minbase:latest > /dev/null
}
