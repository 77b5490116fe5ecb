#!/usr/bin/env bash
# Prints the path of a Python 3 interpreter that can import matplotlib and numpy (needed by
# scripts/plot_sound_wave.py), or exits 1 with a message on stderr. The python3 first on PATH
# (e.g. a pyenv shim) often lacks Debian's python3-matplotlib, so Debian's /usr/bin/python3 is
# tried early. $FLUIDBED_PYTHON, when set, is tried first.
set -u
candidates=()
[ -n "${FLUIDBED_PYTHON:-}" ] && candidates+=("$FLUIDBED_PYTHON")
candidates+=(/usr/bin/python3 /usr/local/bin/python3)
for name in python3 python; do
  path=$(command -v "$name" 2>/dev/null) && candidates+=("$path")
done
for py in "${candidates[@]}"; do
  [ -x "$py" ] || continue
  if "$py" -c 'import sys, matplotlib, numpy; sys.exit(0 if sys.version_info >= (3, 6) else 1)' >/dev/null 2>&1; then
    echo "$py"
    exit 0
  fi
done
echo "fluidbed: no Python 3 with matplotlib and numpy found (tried: ${candidates[*]});" \
     "install Debian's python3-matplotlib and python3-numpy (scripts/install_deps.sh does)" \
     "or set FLUIDBED_PYTHON to such an interpreter" >&2
exit 1
