#!/usr/bin/python3
"""Every file the build and the tests use from the system must come from a Debian package that
scripts/setup.sh names, or from a dependency of one.

A package that is on a machine only because someone installed it by hand makes the build pass
there and fail on a fresh machine; CI runs on the machine the code was written on, so only a
check like this one finds it. What it looks at, for each build folder given:
  - every header the compiler read (the .o.d files that gcc and clang write for CMake),
  - every library linked (link.txt: absolute paths and -lNAME) and loaded (ldd of the outputs),
  - every system file or folder a build rule names (build.make: gencpp, the .msg folders),
  - the compilers and tools of the build (CMakeCache.txt) and every program the tests and the
    scripts run (ctest's own list, PROGRAMS below, and the commands of scripts/*.sh).
The owner of each comes from dpkg -S. The accepted set is the dependency closure of setup.sh's
list (setup.sh --list-packages; nothing here copies it) following Depends and Pre-Depends only,
a virtual package resolved to its installed provider, plus Debian's Essential packages, which
every Debian system has by definition.

  check-packages.py [--setup FILE] BUILD_DIR...      exit 0: all owned; 1: offenders listed
"""
import argparse
import json
import os
import re
import shlex
import shutil
import subprocess
import sys
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

# Programs that test code starts itself (execlp, popen, ChildProcess), which neither ctest's
# list nor the scripts show. A test that starts a new program adds it here.
PROGRAMS = ["sh", "env", "rosmaster", "rosbag", "check_urdf", "python3", "kill",
            # the rviz tests (test/rviz, scripts/rviz-view.sh): the X server xvfb-run starts,
            # robot_state_publisher (not on PATH), ImageMagick's checks of the screenshot
            "Xvfb", "xauth", "/usr/lib/robot_state_publisher/robot_state_publisher", "rviz",
            "import", "convert", "compare", "identify",
            # the DDS tests (test/dds/run-confined.sh, ctest's emulator for them): their network
            # namespace, its loopback, and the independent CDR serializer's runtime
            "unshare", "ip", "/usr/bin/node",
            # the browser tests (test/web)
            "chromium"]

# Shell words that are not programs when they stand first in a command.
SHELL_WORDS = set("""
if then else elif fi for while until do done case esac in function return exit local export
set unset shift source . eval exec trap wait read echo printf cd pwd true false test [ [[ ]] { }
break continue declare readonly let command type hash ulimit umask times getopts builtin
""".split())

SYSTEM_PREFIXES = ("/usr/", "/lib", "/bin/", "/sbin/", "/etc/", "/opt/")


def run(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, errors="replace", **kw)


def setup_packages(setup):
    out = run(["bash", str(setup), "--list-packages"])
    if out.returncode != 0:
        sys.exit(f"check-packages: {setup} --list-packages failed: {out.stderr.strip()}")
    return [p for p in out.stdout.split() if p]


def installed_packages():
    out = run(["dpkg-query", "-W", "-f=${Package}\t${Status}\t${Essential}\t${Provides}\n"])
    installed, essential, provides = set(), set(), defaultdict(set)
    for line in out.stdout.splitlines():
        name, status, ess, prov = (line.split("\t") + ["", "", ""])[:4]
        if not status.endswith("installed") or "not-installed" in status:
            continue
        installed.add(name)
        if ess == "yes":
            essential.add(name)
        for p in prov.split(","):
            p = p.strip().split(" ")[0]
            if p:
                provides[p].add(name)
    return installed, essential, provides


def closure(names, installed, provides):
    """Depends and Pre-Depends, recursively; a virtual name goes to its installed providers."""
    out = run(["apt-cache", "depends", "--recurse", "--no-recommends", "--no-suggests",
               "--no-conflicts", "--no-breaks", "--no-replaces", "--no-enhances"] + names)
    graph, head, virtual_dep = defaultdict(set), None, None
    for line in out.stdout.splitlines():
        if not line.startswith(" "):
            head, virtual_dep = line.strip().split(":")[0], None
            continue
        m = re.match(r"\s+\|?(Depends|PreDepends): (\S+)", line)
        if m:
            dep = m.group(2).split(":")[0]
            virtual_dep = dep if dep.startswith("<") else None
            if virtual_dep is None:
                graph[head].add(dep)
            else:
                graph[head].update(provides.get(dep.strip("<>"), set()) & installed)
        elif virtual_dep is None and line.startswith("    "):
            continue  # the provider lines of a virtual name: taken from dpkg above
    seen, todo = set(), list(names)
    while todo:
        p = todo.pop()
        if p in seen:
            continue
        seen.add(p)
        for d in graph.get(p, ()):
            if d.startswith("<"):
                continue
            todo.append(d)
    return seen


def owners(paths):
    """path -> set of owning packages, trying the spellings of Debian 12's merged /usr."""
    def spellings(p):
        forms = [p, os.path.realpath(p)]
        for f in list(forms):
            for a, b in (("/usr/lib/", "/lib/"), ("/usr/bin/", "/bin/"), ("/usr/sbin/", "/sbin/")):
                if f.startswith(a):
                    forms.append(b + f[len(a):])
                elif f.startswith(b):
                    forms.append(a + f[len(b):])
        return list(dict.fromkeys(forms))

    wanted = defaultdict(set)  # spelling -> original paths
    for p in paths:
        for s in spellings(p):
            wanted[s].add(p)
    found = defaultdict(set)
    names = sorted(wanted)
    for i in range(0, len(names), 400):
        out = run(["dpkg", "-S"] + names[i:i + 400])
        for line in out.stdout.splitlines():
            if line.startswith("diversion "):
                continue
            pkgs, _, path = line.partition(": ")
            if path not in wanted:
                continue
            for pkg in pkgs.split(", "):
                for orig in wanted[path]:
                    found[orig].add(pkg.split(":")[0])
    return found


def is_system(path, build_dirs):
    p = os.path.realpath(path)
    if any(p == str(b) or p.startswith(str(b) + "/") for b in [ROOT] + build_dirs):
        return False
    return path.startswith(SYSTEM_PREFIXES) or p.startswith(SYSTEM_PREFIXES) or p.startswith("/root/")


def depfile_paths(text):
    text = text.replace("\\\n", " ")
    for line in text.splitlines():
        if ":" not in line:
            continue
        _, _, deps = line.partition(": ")
        for tok in re.split(r"(?<!\\) ", deps):
            tok = tok.strip().replace("\\ ", " ")
            if tok.startswith("/"):
                yield tok


def compiler_of(cache):
    values = {}
    for line in cache.read_text(errors="replace").splitlines():
        m = re.match(r"(CMAKE_[A-Z_]+):[A-Z]+=(.*)", line)
        if m:
            values[m.group(1)] = m.group(2)
    return values


def evidence_of_build(build, build_dirs, uses):
    cache = build / "CMakeCache.txt"
    if not cache.exists():
        sys.exit(f"check-packages: {build} is not a configured build folder (no CMakeCache.txt)")
    values = compiler_of(cache)
    # Not CMAKE_LINKER: the Makefile generator links through the compiler (link.txt, below,
    # shows what really runs), so a linker CMake merely found is not used.
    for key in ("CMAKE_CXX_COMPILER", "CMAKE_AR", "CMAKE_RANLIB", "CMAKE_MAKE_PROGRAM",
                "CMAKE_COMMAND", "CMAKE_CTEST_COMMAND"):
        if values.get(key, "").startswith("/"):
            uses.setdefault(values[key], f"{cache} ({key})")
    cxx = values.get("CMAKE_CXX_COMPILER", "c++")
    lib_cache = {}
    for d in (build).rglob("*.o.d"):
        for p in depfile_paths(d.read_text(errors="replace")):
            if is_system(p, build_dirs):
                uses.setdefault(p, f"header read for {d.relative_to(build)}")
    for link in build.rglob("link.txt"):
        for tok in shlex.split(link.read_text(errors="replace")):
            if tok.startswith("-l") and len(tok) > 2:
                name = tok[2:]
                if name not in lib_cache:
                    r = run([cxx, f"-print-file-name=lib{name}.so"]).stdout.strip()
                    if not r.startswith("/"):
                        r = run([cxx, f"-print-file-name=lib{name}.a"]).stdout.strip()
                    lib_cache[name] = r
                tok = lib_cache[name]
            if tok.startswith("/") and is_system(tok, build_dirs) and os.path.exists(tok):
                uses.setdefault(tok, f"linked by {link.relative_to(build)}")
    for rules in build.rglob("build.make"):
        for p in re.findall(r"(?<![\w.-])(/(?:usr|lib|bin|sbin|etc|opt)/[^\s:;\"'()]+)",
                            rules.read_text(errors="replace")):
            if is_system(p, build_dirs) and os.path.exists(p):
                uses.setdefault(p, f"named by the rule {rules.relative_to(build)}")
    for out_dir in (build / "bin", build / "lib"):
        if not out_dir.is_dir():
            continue
        for f in out_dir.iterdir():
            if not f.is_file() or f.read_bytes()[:4] != b"\x7fELF":
                continue
            for m in re.finditer(r"=> (/\S+)", run(["ldd", str(f)]).stdout):
                if is_system(m.group(1), build_dirs):
                    uses.setdefault(m.group(1), f"loaded by {f.relative_to(build)}")
    show = run(["ctest", "--show-only=json-v1"], cwd=build)
    if show.returncode == 0 and show.stdout.strip():
        for t in json.loads(show.stdout).get("tests", []):
            cmd = t.get("command") or []
            if cmd:
                program_use(cmd[0], f"ctest test {t.get('name')} in {build.name}", uses)


def program_use(name, why, uses):
    path = name if name.startswith("/") else shutil.which(name)
    if path is None:
        uses.setdefault(f"(program) {name}", why)
    elif is_system(path, []) or not path.startswith(str(ROOT)):
        uses.setdefault(path, why)


def script_programs(uses):
    """The first word of each simple command in scripts/*.sh and .ci/run."""
    files = sorted((ROOT / "scripts").glob("*.sh")) + [ROOT / ".ci" / "run", ROOT / "env-star.sh"]
    for f in files:
        if not f.exists():
            continue
        for n, line in enumerate(f.read_text().splitlines(), 1):
            line = re.sub(r"(^|\s)#.*", "", line)
            for part in re.split(r"\|\||&&|[|;]|\$\(|`|\bthen\b|\bdo\b|\belse\b", line):
                words = part.strip().split()
                while words and (re.match(r"^\w+=", words[0]) or words[0] in ("exec", "env", "!",
                                                                            "sudo", "$sudo")):
                    words.pop(0)
                if not words:
                    continue
                w = words[0].strip("\"'(")
                if not re.match(r"^[A-Za-z][\w.+-]*$", w) or w in SHELL_WORDS:
                    continue
                if shutil.which(w) is None:
                    continue  # a function of the script, a file argument, a word of a string
                program_use(w, f"run by {f.relative_to(ROOT)}:{n}", uses)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--setup", default=str(ROOT / "scripts" / "setup.sh"),
                    help="the set-up script whose --list-packages is the accepted list")
    ap.add_argument("builds", nargs="+", help="build folders to check")
    args = ap.parse_args()
    builds = [Path(b).resolve() for b in args.builds]

    listed = setup_packages(args.setup)
    installed, essential, provides = installed_packages()
    # The same rule as setup.sh's: a name an installed package Provides is present (that
    # package then stands for it, with its own dependencies).
    providers = {p: provides.get(p, set()) for p in listed if p not in installed}
    not_installed = [p for p, by in providers.items() if not by]
    start = listed + sorted(set().union(*providers.values()))
    accepted = closure(start, installed, provides) | essential

    uses = {}
    for b in builds:
        evidence_of_build(b, builds, uses)
    for p in PROGRAMS:
        program_use(p, "run by a test (check-packages.py PROGRAMS)", uses)
    script_programs(uses)

    missing_programs = sorted(k for k in uses if k.startswith("(program) "))
    paths = [k for k in uses if not k.startswith("(program) ")]
    owned = owners(paths)
    offenders = defaultdict(list)  # package -> [(path, why)]
    unowned = []
    for p in sorted(paths):
        pk = owned.get(p)
        if not pk:
            unowned.append(p)
        elif not pk & accepted:
            offenders[", ".join(sorted(pk))].append(p)

    print(f"check-packages: {len(listed)} packages named by {args.setup}, {len(accepted)} with "
          f"their dependencies; {len(paths)} system files and programs used by "
          f"{', '.join(b.name for b in builds)}")
    bad = False
    for p in not_installed:
        print(f"  NOT INSTALLED: {p} is named by setup but not installed")
        bad = True
    for pkg, files in sorted(offenders.items()):
        print(f"  NOT IN SETUP: {pkg} (not named by setup.sh, nor a dependency of a named package)"
              f"\n      e.g. {files[0]}: {uses[files[0]]}" + (f" (+{len(files) - 1} more files)"
                                                          if len(files) > 1 else ""))
        bad = True
    for p in unowned:
        print(f"  NO PACKAGE: {p} belongs to no Debian package: {uses[p]}")
        bad = True
    for p in missing_programs:
        print(f"  NOT FOUND: {p[len('(program) '):]} is not on PATH: {uses[p]}")
        bad = True
    print("check-packages: " + ("FAILED" if bad else "every file is owned by a package setup names"))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
