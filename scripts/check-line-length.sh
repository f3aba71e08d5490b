#!/usr/bin/env bash
# Fails when a line of the project's text files (C++, CMake, shell, Python, Markdown, XML, YAML)
# is longer than .clang-format's 100 columns (characters, not bytes), naming file and line.
# Markdown table rows and lines that hold a URL are exempt: neither can be broken.
set -euo pipefail
cd "$(dirname "$0")/.."
git ls-files | /usr/bin/python3 -c '
import re, sys
limit = 100
text = re.compile(
    r"(\.(cpp|hpp|h|cmake|in|sh|py|md|xml|launch|yml|yaml)|CMakeLists\.txt|^\.ci/run)$")
long = []
for path in sys.stdin.read().split("\n"):
    if not text.search(path) or path.startswith("fuzz/corpus/"):
        continue
    with open(path, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            line = line.rstrip("\n")
            if len(line) > limit and not line.lstrip().startswith("|") and "://" not in line:
                long.append(f"{path}:{number}: {len(line)} columns")
if long:
    print(f"lines longer than {limit} columns:", *long, sep="\n", file=sys.stderr)
    sys.exit(1)
print(f"every line is within {limit} columns")
'
