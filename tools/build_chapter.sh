#!/usr/bin/env bash
# Build the landing page and ONE chapter, for a quick check while writing it:
#   tools/build_chapter.sh book/ch1_gravimeter      -> /tmp/build_ch1_gravimeter/_build/html/
# Cross-references to other chapters will not resolve in such a partial build
# (the landing page links every chapter: its "undefined label" warnings are
# expected here; any other WARNING is a real one).
set -euo pipefail
cd "$(dirname "$0")/.."
name=$(basename "$1" .ipynb)
toc=$(mktemp /tmp/toc_XXXX.yml)
cat > "$toc" <<EOT
format: jb-book
root: book/intro
parts:
  - caption: Check
    numbered: true
    chapters:
      - file: book/$name
EOT
.venv/bin/jupyter-book build . --toc "$toc" --path-output "/tmp/build_$name" -W --keep-going
rm -f "$toc"
