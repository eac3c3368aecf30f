#!/usr/bin/env bash
# Sourced by setup.sh and fuzz.sh: install_missing TAG PACKAGE... installs the
# Debian packages that dpkg does not list as installed (apt only when one is
# missing, so a machine that has them all is never touched).
install_missing() {
  local tag="$1" p
  shift
  local missing=()
  for p in "$@"; do
    [ -n "$p" ] || continue
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -gt 0 ] || return 0
  echo "[$tag] installing: ${missing[*]}"
  local sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
}
