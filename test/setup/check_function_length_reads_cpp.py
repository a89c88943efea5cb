#!/usr/bin/python3
"""scripts/check-function-length.py measures what it should: braces in strings, characters,
raw strings, comments and preprocessor lines do not count; digit separators are no character
literals; constructors with member initialisers, operators, templates, trailing return types
and lambdas outside any function are functions; a lambda inside a function counts within it;
if, switch, namespaces, classes, arrays and initialisers are not functions. Exit codes: 1 when
a function is too long, 2 when brackets do not balance.

  check_function_length_reads_cpp.py SOURCE_DIR
"""
import subprocess
import sys
import tempfile
from pathlib import Path

CASES = r'''#include <string>
#define OPEN {
#define CLOSE(x) } \
  }
namespace a::b {
namespace {
int helper(int x) {
  const char* s = "}}} { \" }";
  char c = '}', d = '"', e = '\'', f = '{';
  long n = 1'000'000 + 0xFF'FF;
  char g = '{';
  return x;
}
}  // namespace

const char* raw = R"x( } " )" { )x";
const char* raw2 = u8R"(
{ { {
)";

// } a comment with a brace {
/* a block { comment
   } */
struct S : Base {
  S(int a) : a_(a), b_{a, 2}, c_([] { return 1; }()) {
    if (a) {
    }
  }
  int arr[2]{1, 2};
  auto operator()(int x) const noexcept(true) -> std::pair<int, int> {
    return {x, x};
  }
  template <typename T>
  static T twice(T t) {
    return t + t;
  }

 private:
  int a_, b_, c_;
};

auto longLambda = [](int x) {
  for (int i = 0; i < x; ++i) {
  }
  return x;
};

bool S::operator==(const S& o) const { return a_ == o.a_; }
S::~S() {}

void withLambda() {
  auto l = [&](int y) mutable {
    return y;
  };
  switch (1) {
    case 1: {
      break;
    }
  }
}
}  // namespace a::b
'''

EVERY_FUNCTION = """cases.cpp:7: a::b::helper (7 lines)
cases.cpp:25: a::b::S::S (4 lines)
cases.cpp:30: a::b::S::operator() (3 lines)
cases.cpp:33: a::b::S::twice (4 lines)
cases.cpp:42: a::b::longLambda = [] (5 lines)
cases.cpp:48: a::b::S::operator== (1 line)
cases.cpp:49: a::b::S::~S (1 line)
cases.cpp:51: a::b::withLambda (10 lines)
check-function-length: 1 files, 8 functions longer than 0 lines
"""


def run(script, folder, *args):
    return subprocess.run([sys.executable, str(script), *args], cwd=folder,
                          capture_output=True, text=True)


def main():
    script = Path(sys.argv[1]) / "scripts" / "check-function-length.py"
    failures = []
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        (folder / "cases.cpp").write_text(CASES)
        every = run(script, folder, "--max", "0", "cases.cpp")
        if every.returncode != 1 or every.stdout != EVERY_FUNCTION:
            failures.append(f"--max 0: exit {every.returncode}, output:\n{every.stdout}"
                            f"{every.stderr}expected exit 1 and:\n{EVERY_FUNCTION}")
        longest = run(script, folder, "--max", "9", "cases.cpp")
        if longest.returncode != 1 or "withLambda (10 lines)" not in longest.stdout or \
                "helper" in longest.stdout:
            failures.append(f"--max 9: exit {longest.returncode}, {longest.stdout}")
        none = run(script, folder, "--max", "10", "cases.cpp")
        if none.returncode != 0 or not none.stdout.endswith("longer than 10 lines: none\n"):
            failures.append(f"--max 10: exit {none.returncode}, {none.stdout}")
        (folder / "unbalanced.cpp").write_text("#if A\nvoid f() {\n#else\nvoid f(int) {\n"
                                               "#endif\n}\n")
        bad = run(script, folder, "unbalanced.cpp")
        if bad.returncode != 2 or "unbalanced.cpp:" not in bad.stderr:
            failures.append(f"unbalanced: exit {bad.returncode}, {bad.stdout}{bad.stderr}")
    for f in failures:
        print("FAILED:", f)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
