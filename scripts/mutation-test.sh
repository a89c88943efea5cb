#!/usr/bin/env bash
# Mutation test of the driver's safety net (docs/testing.md): disables each guard of the driver
# in turn, in a copy of the tree, and requires the safety tests to fail for every one. Prints
# which guard survived and exits 1 if any did (2 if the run itself could not be made).
#
# A guard is the statement right after a `// guard: <name>` comment, in any tracked C++ file.
# Disabled, an `if (...)` has `false` for its condition (after the init-statement of an
# `if (init; cond)`, which still runs); any other statement is left out. A guard is also
# loosened, not only removed: each comment line `// loosened: A => B` right after its marker is
# a mutant <name>~1, <name>~2, ... in which the expression A of the guard's statement reads B
# (a bound made wider, a strict comparison non-strict): tests that trip a guard only with gross
# violations let such a mutant survive; tests at the bound's edge kill it. So that the whole run
# costs one build, the copy is compiled once with every guard switchable at run time (a
# mutation schema): `if (cond)` becomes `if (!starMutant("<name>") && (cond))`, and the tests
# run once per guard with STAR_MUTANT=<name> (the ROS tests' child processes inherit it). With
# STAR_MUTANT unset the copy is the tree, and the tests must pass: that is checked first. A
# marker on a statement the script cannot rewrite fails the build: an error, not a survivor.
#
#   bash scripts/mutation-test.sh [NAME...]   only the guards named (default: all)
#   bash scripts/mutation-test.sh --list      the guards found, and where
#   bash scripts/mutation-test.sh --diff NAME the guard disabled, as a diff of its file
#
# The copy lives in build-mutation/tree, its build in build-mutation/tree/build (reused across
# runs: only what changed is rebuilt, through ccache). Only the safety tests run, each binary
# stopping at its first failure (--gtest_fail_fast); the ROS safety tests (they need a ROS
# master: one is started when ROS_MASTER_URI is not set) run only for a guard that survived
# the simulated ones.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
work="$root/build-mutation"
tree="$work/tree"
build="$tree/build"
sim_tests=safety_tests
ros_tests=safety_ros_tests

# The guards: "file:line:name" for each marker in the tracked (and new) C++ files, then
# "file:line:name~K" for the K-th `// loosened:` line after it.
list_guards() {
  (cd "$root" && git ls-files -co --exclude-standard -- '*.cpp' '*.hpp' | python3 -c '
import os, re, sys
for f in sys.stdin.read().split("\n"):
    if not f or not os.path.isfile(f):
        continue
    lines = open(f).read().split("\n")
    for i, line in enumerate(lines):
        m = re.match(r"^\s*// guard: ([A-Za-z0-9_-]+)", line)
        if not m:
            continue
        print("%s:%d:%s" % (f, i + 1, m.group(1)))
        k = 0
        for follow in lines[i + 1:]:
            if not re.match(r"^\s*// loosened: .+ => .+", follow):
                break
            k += 1
            print("%s:%d:%s~%d" % (f, i + 1, m.group(1), k))
')
}

# rewrite MODE SRC OUT NAME...: MODE "false" disables the guards named; "schema" makes each
# switchable by STAR_MUTANT. Fails when a marker is not followed by a statement it can rewrite.
rewrite() {
  python3 - "$@" <<'PY'
import re, sys
mode, src, out, names = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]
text = open(src).read()

def skip_quoted(s, k):
    q = s[k]
    k += 1
    while s[k] != q:
        k += 2 if s[k] == '\\' else 1
    return k

def scan(s, pos, stop, must=True):
    """Index of the first char in `stop` at nesting depth 0 from pos, skipping literals; none
    (-1) is an unbalanced statement unless not `must`."""
    depth = 0
    while pos < len(s):
        c = s[pos]
        if c in '"\'':
            pos = skip_quoted(s, pos)
        elif c in '([{':
            depth += 1
        elif c in ')]}':
            if depth == 0 and c in stop:
                return pos
            depth -= 1
        elif depth == 0 and c in stop:
            return pos
        pos += 1
    if not must:
        return -1
    sys.exit("mutation-test: unbalanced statement after a guard marker in " + src)

def marker_end(name):
    """Where the line after guard `name`'s marker starts."""
    m = re.search(r'^[ \t]*// guard: ' + re.escape(name) + r'\b[^\n]*\n', text, re.M)
    if not m:
        sys.exit("mutation-test: no marker for " + name + " in " + src)
    return m.end()

def statement_start(i):
    """The guarded statement's first character: past blank and comment lines from i."""
    while True:
        end = text.find('\n', i)
        line = text[i:end if end >= 0 else len(text)]
        if line.strip() == '' or line.strip().startswith('//'):
            i = end + 1
            continue
        return i + len(line) - len(line.lstrip())

def statement_end(s, i):
    """End of the statement starting at i: an if's condition, or up to its ';'."""
    if re.match(r'if\s*\(', s[i:]):
        return scan(s, s.index('(', i) + 1, ')')
    return scan(s, i, ';')

# Loosenings first, inside each guard's statement: "name~K" makes the K-th `// loosened: A => B`
# of that guard a switch between B (mutant on) and A.
for name in [n for n in names if '~' in n]:
    base, k = name.split('~')
    pos, found = marker_end(base), []
    for _ in range(64):
        mm = re.match(r'[ \t]*// loosened: (.+?) => (.+)\n', text[pos:])
        if not mm:
            break
        found.append((mm.group(1).strip(), mm.group(2).strip()))
        pos += mm.end()
    if int(k) > len(found):
        sys.exit("mutation-test: " + name + ": no such `// loosened:` line in " + src)
    a, b = found[int(k) - 1]
    j = statement_start(pos)
    end = statement_end(text, j)
    stmt = text[j:end]
    if stmt.count(a) != 1:
        sys.exit("mutation-test: " + name + ": '" + a + "' is not once in its guard's statement in " + src)
    new = ('(%s)' % b) if mode == 'false' else '(starMutant("%s") ? (%s) : (%s))' % (name, b, a)
    text = text[:j] + stmt.replace(a, new) + text[end:]
names = [n for n in names if '~' not in n]  # the loosened ones are done

for name in names:
    i = statement_start(marker_end(name))
    off = '!starMutant("%s")' % name
    if re.match(r'if\s*\(', text[i:]):
        open_paren = text.index('(', i)
        close = scan(text, open_paren + 1, ')')
        inner = text[open_paren + 1:close]
        cut, k = 0, scan(inner, 0, ';', False)  # the condition starts after the last top-level ';'
        while k >= 0:
            cut = k + 1
            k = scan(inner, cut, ';', False)
        start = open_paren + 1 + cut
        cond = text[start:close].strip()
        new = 'false' if mode == 'false' else '%s && (%s)' % (off, cond)
        text = text[:start] + (' ' if cut else '') + new + text[close:]
    else:
        end = scan(text, i, ';')
        stmt = text[i:end + 1]
        new = '(void)0;' if mode == 'false' else 'if (%s) { %s }' % (off, stmt)
        text = text[:i] + new + text[end + 1:]

if mode == 'schema' and names:
    text = ('// Mutation schema written by scripts/mutation-test.sh: STAR_MUTANT names the guard\n'
            '// that is disabled.\n#include <cstdlib>\n#include <cstring>\n'
            'namespace {\n[[maybe_unused]] bool starMutant(const char* name) {\n'
            '  static const char* const active = std::getenv("STAR_MUTANT");\n'
            '  return active && std::strcmp(active, name) == 0;\n}\n}  // namespace\n' + text)
open(out, 'w').write(text)
PY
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
find_guard() {  # the "file:line:name" entry of guard $1 (plain bash: no awk on a bare Debian)
  local g
  for g in "${guards[@]}"; do [ "${g##*:}" = "$1" ] && printf '%s\n' "$g"; done
  return 0
}
case "${1:-}" in
  --list)
    printf '%s\n' "${guards[@]}"
    exit 0
    ;;
  --diff)
    g="$(find_guard "${2:-}")"
    [ -n "$g" ] || { echo "mutation-test: no guard named '${2:-}' (see --list)" >&2; exit 2; }
    out="$(mktemp)"
    rewrite false "$root/${g%%:*}" "$out" "$2"
    diff -u "$root/${g%%:*}" "$out" || true
    rm -f "$out"
    exit 0
    ;;
esac
if [ $# -gt 0 ]; then
  selected=()
  for name in "$@"; do
    g="$(find_guard "$name")"
    [ -n "$g" ] || { echo "mutation-test: no guard named '$name' (see --list)" >&2; exit 2; }
    selected+=("$g")
  done
  guards=("${selected[@]}")
fi

start=$(date +%s)
mkdir -p "$tree"
# The copy: every file as in the tree (the files with markers as their schema), written only
# when it differs, so that make rebuilds only what changed since the last run.
mapfile -t every_guard < <(list_guards)
marked="$(printf '%s\n' "${every_guard[@]}" | cut -d: -f1 | sort -u)"
staged="$work/staged"
(cd "$root" && git ls-files -co --exclude-standard) | while read -r f; do
  [ -f "$root/$f" ] || continue
  if grep -qxF "$f" <<<"$marked"; then
    names=()
    for g in "${every_guard[@]}"; do [ "${g%%:*}" = "$f" ] && names+=("${g##*:}"); done
    rewrite schema "$root/$f" "$staged" "${names[@]}"
  else
    cp "$root/$f" "$staged"
  fi
  if ! cmp -s "$staged" "$tree/$f"; then
    mkdir -p "$(dirname "$tree/$f")"
    mv "$staged" "$tree/$f"
  fi
done
rm -f "$staged"

werror=OFF
if [ -f "$root/build/CMakeCache.txt" ]; then  # the same flags as build/: shared ccache entries
  werror="$(sed -n 's/^STAR_WERROR:BOOL=//p' "$root/build/CMakeCache.txt")"
  werror="${werror:-OFF}"
fi
cmake -S "$tree" -B "$build" -DCMAKE_BUILD_TYPE=Release -DSTAR_WERROR="$werror" \
  >"$work/configure.log" 2>&1 || {
  echo "mutation-test: configure failed, see $work/configure.log" >&2
  exit 2
}
if ! cmake --build "$build" -j2 --target "$sim_tests" "$ros_tests" >"$work/build.log" 2>&1; then
  echo "mutation-test: the copy with its guards made switchable does not build (a marker on a" \
    "statement the script cannot rewrite?), see $work/build.log" >&2
  exit 2
fi
echo "mutation-test: ${#guards[@]} guards, copy built ($(($(date +%s) - start)) s)"

have_ros=1
if [ -z "${ROS_MASTER_URI:-}" ]; then
  if command -v rosmaster >/dev/null; then
    # shellcheck source=/dev/null
    source "$root/scripts/ros-master.sh" >/dev/null
  else
    have_ros=0
    echo "mutation-test: no ROS master and no rosmaster: the ROS safety tests are left out"
  fi
fi

# Runs one test binary with STAR_MUTANT=$1 (empty: none), stopping at its first failure, and
# more gtest arguments after the binary; prints the first failed test.
run_tests() {
  local mutant="$1" bin="$2" log="$work/test-$2.log"
  shift 2
  # LD_LIBRARY_PATH too: env-star.sh puts build/lib on it, which would win over the copy's
  # RUNPATH and load the unmutated shared libraries (the line planner's guards are in one).
  if env STAR_MUTANT="$mutant" STAR_CFG_PATH="$tree/cfg:$tree/urdf" STAR_PLUGIN_PATH="$build/lib" \
    LD_LIBRARY_PATH="$build/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" \
    timeout 600 "$build/bin/$bin" --gtest_fail_fast "$@" >"$log" 2>&1; then
    return 0
  fi
  local failed
  failed="$(grep -m1 -E '^\[  FAILED  \] [A-Za-z]' "$log" |
    sed -E 's/^\[  FAILED  \] ([^ ,]+).*/\1/' || true)"
  echo "${failed:-$bin crashed or timed out}"
  cp "$log" "$work/failed-${mutant:-none}-$bin.log"
  return 1
}

# Unmutated, the copy must pass, or a failure would prove nothing.
bins=("$sim_tests")
[ $have_ros = 1 ] && bins+=("$ros_tests")
for bin in "${bins[@]}"; do
  if ! why="$(run_tests "" "$bin")"; then
    echo "mutation-test: with no guard disabled, $bin fails: $why" \
      "(see $work/failed-none-$bin.log)" >&2
    exit 2
  fi
done
echo "mutation-test: with no guard disabled the safety tests pass ($(($(date +%s) - start)) s)"

survived=()
inconclusive=()
for g in "${guards[@]}"; do
  file="${g%%:*}"
  name="${g##*:}"
  t0=$(date +%s)
  if why="$(run_tests "$name" "$sim_tests")"; then
    if [ $have_ros = 1 ] && ! why="$(run_tests "$name" "$ros_tests")"; then
      # The ROS tests run in real time: a kill counts only if that test passes unmutated.
      if run_tests "" "$ros_tests" --gtest_filter="$why" >/dev/null; then
        verdict="killed by $why"
      else
        verdict="INCONCLUSIVE: $why fails with no guard disabled too"
        inconclusive+=("$name")
      fi
    else
      verdict="SURVIVED"
      survived+=("$name")
    fi
  else
    verdict="killed by $why"
  fi
  printf '  %-20s %-46s %s (%d s)\n' "$name" "$file" "$verdict" $(($(date +%s) - t0))
done

echo "mutation-test: $((${#guards[@]} - ${#survived[@]} - ${#inconclusive[@]})) of ${#guards[@]} guards killed" \
  "in $(($(date +%s) - start)) s"
if [ ${#inconclusive[@]} -gt 0 ]; then
  echo "mutation-test: INCONCLUSIVE (a ROS test failed also unmutated): ${inconclusive[*]}" >&2
fi
if [ ${#survived[@]} -gt 0 ]; then
  echo "mutation-test: SURVIVED (no safety test fails without them): ${survived[*]}" >&2
fi
[ ${#survived[@]} -eq 0 ] && [ ${#inconclusive[@]} -eq 0 ]
