#!/usr/bin/env bash
# One-command set-up: installs the missing Debian packages, then makes the
# project's virtual environment (.venv, from Debian's python3 with system
# site-packages so ROS's Python modules are visible) with pinned requirements.
# Idempotent and quiet when nothing is missing.
set -euo pipefail
cd "$(dirname "$0")/.."

missing=()
while read -r pkg; do
  [[ -z "$pkg" || "$pkg" == \#* ]] && continue
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$pkg")
  fi
done < tools/apt-packages.txt

if (( ${#missing[@]} )); then
  echo "[setup] installing Debian packages: ${missing[*]}"
  sudo=""
  [[ $(id -u) -eq 0 ]] || sudo="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq "${missing[@]}" >/dev/null
fi

# The venv is rebuilt only when requirements.txt changes (stamp holds its hash).
stamp=.venv/.requirements.sha256
want=$(sha256sum requirements.txt | cut -d' ' -f1)
if [[ ! -x .venv/bin/python || ! -f $stamp || "$(cat "$stamp")" != "$want" ]]; then
  echo "[setup] making .venv (Debian python3 + pinned requirements.txt)"
  [[ -x .venv/bin/python ]] || /usr/bin/python3 -m venv --system-site-packages .venv
  # (the grep drops this machine's pip-config warnings about absent local indexes)
  .venv/bin/python -m pip install -q --disable-pip-version-check -r requirements.txt \
    2> >(grep -v "^WARNING: Location .* is ignored" >&2)
  echo "$want" > "$stamp"
fi
