# Sourced by the scripts in scripts/: ensure_packages WHO PACKAGE... installs with apt
# (sudo when not root) the Debian packages of the list that are not installed, saying
# which, as "WHO: installing ...". A fresh Debian 12 machine gets everything from the
# scripts themselves, never from hand installs.
ensure_packages() {
  local who="$1"; shift
  local missing=() p
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  ((${#missing[@]})) || return 0
  echo "$who: installing ${missing[*]}"
  local sudo=""
  [ "$(id -u)" != 0 ] && sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
}
