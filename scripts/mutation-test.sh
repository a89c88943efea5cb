#!/usr/bin/env bash
# Mutation test of the driver's safety net (docs/testing.md): disables each guard of the driver
# in turn, in a copy of the tree, rebuilds what the safety tests need and requires them to fail.
# Prints which guard survived and exits 1 if any did (2 if the run itself could not be made).
#
# A guard is the statement right after a `// guard: <name>` comment, in any tracked file. It is
# disabled thus: an `if (...)` gets `false` as its condition (after the init-statement of an
# `if (init; cond)`, which still runs); any other statement becomes `(void)0;`. A guard whose
# mutant does not compile is an error: the marker is on a statement this script cannot disable.
#
#   bash scripts/mutation-test.sh [NAME...]   only the guards named (default: all)
#   bash scripts/mutation-test.sh --list      the guards found, and where
#   bash scripts/mutation-test.sh --diff NAME the mutant of one guard, as a diff
#
# The copy lives in build-mutation/tree (its build in build-mutation/tree/build, reused across
# mutants and runs; ccache makes a rebuild of an already seen mutant a cache hit). Only the
# safety tests run, each binary stopping at its first failure (--gtest_fail_fast); the ROS
# safety tests (they need a ROS master; one is started when ROS_MASTER_URI is not set) run only
# for a mutant that survived the simulated ones.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
work="$root/build-mutation"
tree="$work/tree"
build="$tree/build"
sim_targets=(safety_tests)
ros_targets=(safety_ros_tests)

# The guards: "file:line:name" for each marker in the tracked files.
list_guards() {
  (cd "$root" && git ls-files -co --exclude-standard -- '*.cpp' '*.hpp' |
    while read -r f; do
      [ -f "$f" ] && grep -n -E '^[[:space:]]*// guard: [A-Za-z0-9_-]+' "$f" |
        sed -E "s|^([0-9]+):[[:space:]]*// guard: ([A-Za-z0-9_-]+).*|$f:\1:\2|" || true
    done)
}

mapfile -t guards < <(list_guards)
if [ ${#guards[@]} -eq 0 ]; then
  echo "mutation-test: no '// guard: <name>' marker found" >&2
  exit 2
fi
dups="$(printf '%s\n' "${guards[@]}" | cut -d: -f3 | sort | uniq -d)"
if [ -n "$dups" ]; then
  echo "mutation-test: guard names used twice: $dups" >&2
  exit 2
fi
if [ "${1:-}" = "--list" ]; then
  printf '%s\n' "${guards[@]}"
  exit 0
fi
if [ $# -gt 0 ] && [ "$1" != "--diff" ]; then
  selected=()
  for name in "$@"; do
    match="$(printf '%s\n' "${guards[@]}" | awk -F: -v n="$name" '$3 == n' || true)"
    if [ -z "$match" ]; then
      echo "mutation-test: no guard named '$name' (see --list)" >&2
      exit 2
    fi
    selected+=("$match")
  done
  guards=("${selected[@]}")
fi

# Writes FILE with the guard NAME disabled to OUT; fails when the statement is not found.
mutate() {
  python3 - "$1" "$2" "$3" <<'PY'
import re, sys
src, name, out = sys.argv[1], sys.argv[2], sys.argv[3]
text = open(src).read()
m = re.search(r'^[ \t]*// guard: ' + re.escape(name) + r'\b[^\n]*\n', text, re.M)
if not m:
    sys.exit("no marker for " + name)
i = m.end()
# Skip blank and comment lines up to the statement.
while True:
    line_end = text.find('\n', i)
    line = text[i:line_end if line_end >= 0 else len(text)]
    if line.strip() == '' or line.strip().startswith('//'):
        i = line_end + 1
        continue
    break
i += len(line) - len(line.lstrip())

def scan(pos, stop):
    """Index of the first top-level char in `stop` from pos, skipping strings and nesting."""
    depth = 0
    while pos < len(text):
        c = text[pos]
        if c in '"\'':
            q = c
            pos += 1
            while text[pos] != q:
                pos += 2 if text[pos] == '\\' else 1
        elif c in '([{':
            depth += 1
        elif c in ')]}':
            if depth == 0 and c in stop:
                return pos
            depth -= 1
        elif depth == 0 and c in stop:
            return pos
        pos += 1
    sys.exit("unbalanced statement after the marker of " + name)

if re.match(r'if\s*\(', text[i:]):
    open_paren = text.index('(', i)
    close = scan(open_paren + 1, ')')
    inner = text[open_paren + 1:close]
    # The condition starts after the last top-level ';' (the init-statement stays).
    cut, depth, k = 0, 0, 0
    while k < len(inner):
        c = inner[k]
        if c in '"\'':
            q = c
            k += 1
            while inner[k] != q:
                k += 2 if inner[k] == '\\' else 1
        elif c in '([{':
            depth += 1
        elif c in ')]}':
            depth -= 1
        elif c == ';' and depth == 0:
            cut = k + 1
        k += 1
    cond_start = open_paren + 1 + cut
    text = text[:cond_start] + (' false' if cut else 'false') + text[close:]
else:
    end = scan(i, ';')
    text = text[:i] + '(void)0' + text[end:]
open(out, 'w').write(text)
PY
}

if [ "${1:-}" = "--diff" ]; then
  g="$(printf '%s\n' "${guards[@]}" | awk -F: -v n="${2:-}" '$3 == n')"
  [ -n "$g" ] || { echo "mutation-test: no guard named '${2:-}'" >&2; exit 2; }
  out="$(mktemp)"
  mutate "$root/${g%%:*}" "${2}" "$out"
  diff -u "$root/${g%%:*}" "$out" || true
  rm -f "$out"
  exit 0
fi

# The copy: every tracked (and untracked, not ignored) file, copied only when it differs so that
# make rebuilds only what changed since the last run.
sync_tree() {
  mkdir -p "$tree"
  (cd "$root" && git ls-files -co --exclude-standard) | while read -r f; do
    [ -f "$root/$f" ] || continue
    if ! cmp -s "$root/$f" "$tree/$f"; then
      mkdir -p "$(dirname "$tree/$f")"
      cp "$root/$f" "$tree/$f"  # a new mtime: make rebuilds what depends on it
    fi
  done
}

build_targets() {  # quiet; the log is kept for a failure
  cmake --build "$build" -j2 --target "$@" >"$work/build.log" 2>&1
}

# Runs one test binary, stopping at its first failure; prints the first failed test, if any.
run_tests() {
  local bin="$1" log="$work/test.log"
  if env STAR_CFG_PATH="$tree/cfg:$tree/urdf" STAR_PLUGIN_PATH="$build/lib" \
    timeout 600 "$build/bin/$bin" --gtest_fail_fast >"$log" 2>&1; then
    return 0
  fi
  local failed
  failed="$(grep -m1 -E '^\[  FAILED  \] [A-Za-z]' "$log" | sed -E 's/^\[  FAILED  \] ([^ ,]+).*/\1/' || true)"
  echo "${failed:-$bin crashed or timed out (see $log)}"
  return 1
}

start=$(date +%s)
sync_tree
werror=OFF
if [ -f "$root/build/CMakeCache.txt" ]; then  # the same flags: ccache entries are shared
  werror="$(sed -n 's/^STAR_WERROR:BOOL=//p' "$root/build/CMakeCache.txt")"
  werror="${werror:-OFF}"
fi
cmake -S "$tree" -B "$build" -DCMAKE_BUILD_TYPE=Release -DSTAR_WERROR="$werror" >"$work/configure.log" 2>&1 ||
  { echo "mutation-test: configure failed, see $work/configure.log" >&2; exit 2; }

have_ros=1
if ! build_targets "${sim_targets[@]}" "${ros_targets[@]}"; then
  echo "mutation-test: the unmutated tree does not build, see $work/build.log" >&2
  exit 2
fi
if [ -z "${ROS_MASTER_URI:-}" ]; then
  if command -v rosmaster >/dev/null; then
    # shellcheck source=/dev/null
    source "$root/scripts/ros-master.sh" >/dev/null
  else
    have_ros=0
    echo "mutation-test: no ROS master and no rosmaster: the ROS safety tests are left out"
  fi
fi

# The unmutated tree must pass, or a failure would prove nothing.
for bin in "${sim_targets[@]}" $([ $have_ros = 1 ] && echo "${ros_targets[@]}"); do
  if ! why="$(run_tests "$bin")"; then
    echo "mutation-test: the unmutated tree fails $why (see $work/test.log)" >&2
    exit 2
  fi
done
echo "mutation-test: ${#guards[@]} guards, baseline passes ($(($(date +%s) - start)) s)"

survived=()
broken=()
for g in "${guards[@]}"; do
  file="${g%%:*}"
  name="${g##*:}"
  t0=$(date +%s)
  if ! mutate "$root/$file" "$name" "$tree/$file"; then
    broken+=("$name")
    cp "$root/$file" "$tree/$file"
    continue
  fi
  verdict=""
  if ! build_targets "${sim_targets[@]}" $([ $have_ros = 1 ] && echo "${ros_targets[@]}"); then
    verdict="DOES NOT COMPILE (see $work/build-$name.log)"
    cp "$work/build.log" "$work/build-$name.log"
    broken+=("$name")
  elif why="$(run_tests "${sim_targets[0]}")"; then
    if [ $have_ros = 1 ] && ! why="$(run_tests "${ros_targets[0]}")"; then
      verdict="killed by $why"
    else
      verdict="SURVIVED"
      survived+=("$name")
    fi
  else
    verdict="killed by $why"
  fi
  printf '  %-22s %-40s %s (%d s)\n' "$name" "$file" "$verdict" $(($(date +%s) - t0))
  cp "$root/$file" "$tree/$file"  # restored; the next build recompiles it (a cache hit)
done
build_targets "${sim_targets[@]}" || true  # leave the copy built as the tree is

echo "mutation-test: $((${#guards[@]} - ${#survived[@]} - ${#broken[@]})) of ${#guards[@]} guards killed in $(($(date +%s) - start)) s"
if [ ${#broken[@]} -gt 0 ]; then
  echo "mutation-test: could not disable: ${broken[*]}" >&2
fi
if [ ${#survived[@]} -gt 0 ]; then
  echo "mutation-test: SURVIVED (no safety test fails without them): ${survived[*]}" >&2
  exit 1
fi
[ ${#broken[@]} -eq 0 ] || exit 2
