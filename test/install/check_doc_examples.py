#!/usr/bin/python3
"""docs/framework.md shows the example project's files verbatim, so that what a reader copies is
what the install test builds and runs. Each file is shown as a fenced block right after a line
`<!-- file: examples/my_star_project/PATH -->`; every file of the project is shown once.

  check_doc_examples.py SOURCE_DIR      exit 0: all shown and equal; 1: each difference listed
"""
import difflib
import re
import sys
from pathlib import Path

PROJECT = "examples/my_star_project"
MARK = re.compile(r"^<!-- file: (\S+) -->\n```[a-z]*\n(.*?)^```$", re.S | re.M)


def main(root: Path) -> int:
    doc = root / "docs" / "framework.md"
    shown = {}
    errors = []
    for m in MARK.finditer(doc.read_text()):
        name, body = m.group(1), m.group(2)
        if name in shown:
            errors.append(f"{doc}: {name} is shown twice")
        shown[name] = body
    files = sorted(str(p.relative_to(root)) for p in (root / PROJECT).rglob("*") if p.is_file())
    for name in files:
        if name not in shown:
            errors.append(f"{doc}: {name} is not shown (add it after <!-- file: {name} -->)")
            continue
        actual = (root / name).read_text()
        if shown[name] != actual:
            diff = difflib.unified_diff(actual.splitlines(), shown[name].splitlines(),
                                        f"{name} (the file)", f"{name} (framework.md)",
                                        lineterm="")
            errors.append("\n".join(diff))
    for name in sorted(set(shown) - set(files)):
        errors.append(f"{doc}: shows {name}, which is not a file of {PROJECT}")
    for e in errors:
        print(e)
    print(f"{len(files)} files of {PROJECT}: {len(files) - len(errors)} shown verbatim"
          if not errors else f"{len(errors)} differences")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main(Path(sys.argv[1])))
