#!/usr/bin/env bash
# Writes docs/cli-reference.md from the tool's own --help texts.
# Usage: bash scripts/cli-reference.sh [HANDSEG]
set -euo pipefail
cd "$(dirname "$0")/.."
tool=${1:-build/release/tools/handseg/handseg}
"$tool" help --markdown > docs/cli-reference.md.tmp
mv docs/cli-reference.md.tmp docs/cli-reference.md
echo "wrote docs/cli-reference.md"
