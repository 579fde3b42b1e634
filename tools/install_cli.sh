#!/usr/bin/env bash
# Installs the `sorts` console script into the project's venv: it runs
# sorts.cli on the venv's python inside the built workspace's environment
# (install/setup.bash), so subcommands that start ROS nodes find the package,
# and reads config/ from the checkout, so edits there need no rebuild.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
target="$root/.venv/bin/sorts"
script="#!/usr/bin/env bash
# The SoRTS-ROS command line of $root (written by tools/install_cli.sh).
source \"$root/install/setup.bash\"
export PATH=\"$root/.venv/bin:\$PATH\"
export SORTS_SHARE_DIR=\"\${SORTS_SHARE_DIR:-$root}\"
exec \"$root/.venv/bin/python3\" -m sorts.cli \"\$@\""
if [[ ! -f $target || "$(cat "$target")" != "$script" ]]; then
  printf '%s\n' "$script" > "$target"
  chmod +x "$target"
fi
