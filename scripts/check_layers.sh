#!/usr/bin/env bash
# Every include runs downward (docs/architecture.md, "Layers"): a library's own sources include
# only the layers below it. Tests (any tests/ folder) may include anything.
#   core         the plugin SDK: mavex/core only
#   sim          + mavex/sim
#   experiments  + mavex/experiments (sweeps, reports)
#   viewer       + mavex/viewer (it reads run directories, as reports do)
#   app          the mavex program: everything
#   maps sensors vehicles plugins: plugins, which see the SDK only (their own headers are local)
#   scripts/check_layers.sh [SOURCE_DIR]   exit 1 and the offending lines when one runs upward
set -euo pipefail
cd "${1:-$(dirname "${BASH_SOURCE[0]}")/..}"
declare -A allowed=(
  [core]="core"
  [sim]="core sim"
  [experiments]="core sim experiments"
  [viewer]="core sim experiments viewer"
  [app]="core sim experiments viewer"
  [maps]="core" [sensors]="core" [vehicles]="core" [plugins]="core"
)
bad=0
for layer in "${!allowed[@]}"; do
  pattern="$(printf '%s\n' ${allowed[$layer]} | paste -sd'|')"
  while IFS= read -r line; do
    echo "upward include in $layer/ (allowed: ${allowed[$layer]}): $line"
    bad=1
  done < <(find "$layer" \( -name '*.cpp' -o -name '*.h' \) -not -path '*/tests/*' -print0 |
           xargs -0 grep -Hn '#include [<"]mavex/' | grep -Ev "#include [<\"]mavex/($pattern)/" || true)
done
[ "$bad" -eq 0 ] && echo "ok: every include of core, sim, experiments, viewer, app and the plugins runs downward"
exit "$bad"
