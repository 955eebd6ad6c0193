#!/usr/bin/env bash
# The Debian packages the tests need, listed once; `make test` and .ci/run both call this.
#
#   .ci/system-packages.sh      install whichever of them are missing; do nothing if none is
#
# What each is for:
#   make                        the README's commands (.ci/run calls `make test`)
#   liburdfdom-tools            check_urdf (tests/config/test_robot_model.py)
#   texlive-latex-base          pdflatex (the tables are compiled in tests/report/, ...)
#   texlive-latex-recommended   booktabs.sty, which the tables use
#   poppler-utils               pdfinfo, pdftoppm (figures' pages and pixels)
#   slurmctld slurmd            a one-node SLURM cluster for tests/workflow/test_slurm.py
#   slurm-client munge          (.ci/slurm-cluster.sh starts and stops the daemons itself)
#
# The check is fast and asks no package server: dpkg-query on Debian, else `command -v` of a
# command each package provides. If some are missing, they are installed with apt-get, as root or
# through passwordless sudo. Where that cannot be done (not root and no `sudo -n`, or no apt-get),
# it stops with one line naming the missing packages and the command that installs them: exit 2.
# An apt-get that fails prints its log: exit 1.
set -euo pipefail

PACKAGES=(
    make
    liburdfdom-tools
    texlive-latex-base
    texlive-latex-recommended
    poppler-utils
    slurmctld
    slurmd
    slurm-client
    munge
)

# Without dpkg (not Debian): a package counts as present if what the tests use from it is there.
probe() {
    case $1 in
        make) command -v make ;;
        liburdfdom-tools) command -v check_urdf ;;
        texlive-latex-base) command -v pdflatex ;;
        texlive-latex-recommended) command -v kpsewhich && kpsewhich booktabs.sty ;;
        poppler-utils) command -v pdfinfo && command -v pdftoppm ;;
        slurmctld | slurmd) command -v "$1" ;;
        slurm-client) command -v sbatch ;;
        munge) command -v munged ;;
    esac >/dev/null 2>&1
}

missing_packages() {
    local installed
    if command -v dpkg-query >/dev/null 2>&1; then
        # one call for all; a package never installed is reported on stderr, not listed
        installed=$(dpkg-query -W -f='${Package} ${db:Status-Abbrev}\n' "${PACKAGES[@]}" \
            2>/dev/null | awk '$2 ~ /^ii/ {print $1}' || true)
        for package in "${PACKAGES[@]}"; do
            grep -qxF "$package" <<<"$installed" || echo "$package"
        done
    else
        for package in "${PACKAGES[@]}"; do
            probe "$package" || echo "$package"
        done
    fi
}

mapfile -t missing < <(missing_packages)
[ ${#missing[@]} -eq 0 ] && exit 0

install="sudo apt-get update && sudo apt-get install -y --no-install-recommends ${missing[*]}"
stop() {
    echo "system-packages: missing Debian packages the tests need: ${missing[*]} ($1); install" \
        "them with: $2" >&2
    exit 2
}
if ! command -v apt-get >/dev/null 2>&1; then
    stop "no apt-get here" "your system's package manager (on Debian: $install)"
fi
if [ "$(id -u)" -eq 0 ]; then
    sudo=()
elif command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
    sudo=(sudo -n)
else
    stop "not root, and no passwordless sudo" "$install"
fi

echo "system-packages: installing ${missing[*]}" >&2
log=$(mktemp "${TMPDIR:-/tmp}/system-packages.XXXXXX.log")
export DEBIAN_FRONTEND=noninteractive
if ! { "${sudo[@]}" apt-get update -qq &&
    "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"; } >"$log" 2>&1; then
    cat "$log" >&2
    echo "system-packages: apt-get failed (log above, and in $log)" >&2
    exit 1
fi
rm -f "$log"
mapfile -t missing < <(missing_packages)
if [ ${#missing[@]} -ne 0 ]; then
    echo "system-packages: still missing after apt-get install: ${missing[*]}" >&2
    exit 1
fi
