#!/usr/bin/env bash
# The repository stands on its own (the docs test, label `docs`):
#   - every relative link and image of README.md and docs/*.md, `[..](path)` or
#     `![..](path)` (anchors and http(s) links aside), names a file that exists;
#   - no comment, doc or script cites a design document outside the repository (the
#     upper-case design notes, or the shared folder beside the repository): the design
#     is docs/design.md.
#
#   tests/docs/check_references.sh SOURCE_DIR
set -uo pipefail
source=${1:?usage: check_references.sh SOURCE_DIR}
cd "$source" || exit 2
status=0
TMPDIR_REFS=$(mktemp -d)
trap 'rm -rf "$TMPDIR_REFS"' EXIT

for page in README.md docs/*.md; do
    dir=$(dirname "$page")
    # Link targets, one per line, with their line numbers.
    grep -n -o '\]([^)[:space:]]*)' "$page" | while IFS= read -r hit; do
        line=${hit%%:*}
        target=${hit#*:](}
        target=${target%)}
        target=${target%%#*}
        case "$target" in '' | http://* | https://* | mailto:*) continue ;; esac
        if [[ ! -e $dir/$target ]]; then
            echo "$page:$line: link to $target, which does not exist"
            echo broken >>"$TMPDIR_REFS/broken"
        fi
    done
done

outside=$(grep -rn -I -e 'DESIGN\.md' -e '\.\./shared/' -e '/work/[s]hared' \
    src include tests docs scripts cmake shaders examples bench README.md CMakeLists.txt \
    2>/dev/null || true)
if [[ -n $outside ]]; then
    echo "cites a document outside the repository (cite docs/design.md instead):"
    echo "$outside"
    status=1
fi
if [[ -s $TMPDIR_REFS/broken ]]; then status=1; fi
if [[ $status == 0 ]]; then echo "references: every link resolves, nothing cites outside the repository"; fi
exit $status
