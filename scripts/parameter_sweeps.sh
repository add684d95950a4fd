#!/usr/bin/env bash
# Regenerates docs/parameters.md and docs/images/sweep_*.png (a few minutes on 2 cores).
# The work is done by scripts/parameter_sweeps.py (Python standard library only); this wrapper
# checks what it needs first. Options are passed on: --keep, --only KEYS, --threads N,
# --doc-only RESULTS.json (see --help). Needs ImageMagick's `convert` and built tools.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
python=/usr/bin/python3
[[ -x "$python" ]] || { echo "parameter_sweeps: error: $python not found" >&2; exit 1; }
command -v convert >/dev/null || {
    echo "parameter_sweeps: error: ImageMagick's convert not found" \
         "(apt-get install -y imagemagick)" >&2
    exit 1
}
exec "$python" "$here/parameter_sweeps.py" "$@"
