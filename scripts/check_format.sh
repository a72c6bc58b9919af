#!/usr/bin/env bash
# The format check (issue 12), run by scripts/test.sh before the build:
#  1. clang-format (.clang-format at the root) on the C++ files changed since a base commit:
#     scripts/check_format.sh [BASE] or SOILCAL_FORMAT_BASE=BASE; default: the merge-base with
#     origin/main if there is one and HEAD is not on it, else HEAD~1. Uncommitted and untracked
#     files count as changed.
#     A clone without a parent commit (shallow, or a single commit) has no base: nothing is checked.
#  2. over the whole tree, no line of non-test C++ (everything outside tests/) longer than 120
#     columns, the .clang-format limit.
# scripts/check_format.sh --fix [BASE] formats the changed files in place instead of checking them.
set -euo pipefail
cd "$(dirname "$0")/.."

fix=false
if [ "${1:-}" = --fix ]; then
  fix=true
  shift
fi
base="${1:-${SOILCAL_FORMAT_BASE:-}}"
if [ -z "$base" ]; then
  if git rev-parse -q --verify origin/main >/dev/null; then
    base="$(git merge-base HEAD origin/main || true)"
    # On origin/main itself (CI of a push to main) the merge-base is HEAD: check the last commit.
    [ "$base" = "$(git rev-parse HEAD)" ] && base=""
  fi
  if [ -z "$base" ] && git rev-parse -q --verify 'HEAD~1^{commit}' >/dev/null; then
    base=HEAD~1
  fi
fi

cxx=('*.cpp' '*.hpp' '*.h' '*.cc')
status=0

# ---- 1. clang-format on the changed files
if [ -z "$base" ]; then
  echo "check_format: no base commit (shallow or single-commit clone): no files checked with clang-format"
else
  if ! command -v clang-format >/dev/null 2>&1; then
    echo "check_format: clang-format is not installed (scripts/setup.sh installs it)" >&2
    exit 1
  fi
  mapfile -t changed < <( { git diff --name-only --diff-filter=ACMR "$base" -- "${cxx[@]}";
                            git ls-files --others --exclude-standard -- "${cxx[@]}"; } | sort -u)
  files=()
  for f in "${changed[@]}"; do [ -f "$f" ] && files+=("$f"); done
  echo "check_format: ${#files[@]} C++ file(s) changed since $(git rev-parse --short "$base") ($base); $(clang-format --version)"
  if [ ${#files[@]} -gt 0 ]; then
    if $fix; then
      clang-format -i "${files[@]}"
      echo "check_format: formatted ${files[*]}"
    elif ! clang-format --dry-run --Werror "${files[@]}"; then
      echo "check_format: the files above are not formatted; run scripts/check_format.sh --fix $base" >&2
      status=1
    fi
  fi
fi

# ---- 2. no non-test C++ line over 120 columns, anywhere
mapfile -t listed < <(git ls-files --cached --others --exclude-standard -- "${cxx[@]}" | grep -v '^tests/' || true)
sources=()
for f in "${listed[@]}"; do [ -f "$f" ] && sources+=("$f"); done
long="$(LC_ALL=C.UTF-8 awk 'length($0) > 120 { printf "%s:%d: %d columns\n", FILENAME, FNR, length($0) }' \
          "${sources[@]}")"
if [ -n "$long" ]; then
  echo "$long" >&2
  echo "check_format: $(echo "$long" | wc -l) non-test C++ line(s) over 120 columns (see above)" >&2
  status=1
else
  echo "check_format: no non-test C++ line over 120 columns (${#sources[@]} files)"
fi
exit $status
