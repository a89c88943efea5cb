#!/usr/bin/env python3
"""ROS 2 .msg files to IDL, as rosidl writes it (module pkg { module msg { struct Name }}), for
fastddsgen -typeros2, which adds the dds_ module and the trailing underscore itself. Used by the
DDS tests so that their Fast DDS peer's types come from the message definitions, not from the
transport's IDL.

  msg_to_idl.py OUT_DIR PKG_DIR...   (each PKG_DIR is <pkg> holding msg/*.msg)
"""
import os
import re
import sys

PRIMITIVES = {
    "bool": "boolean", "byte": "octet", "char": "uint8", "float32": "float",
    "float64": "double", "int8": "int8", "uint8": "uint8", "int16": "int16",
    "uint16": "uint16", "int32": "int32", "uint32": "uint32", "int64": "int64",
    "uint64": "uint64", "string": "string",
}


def idl_type(pkg, base, includes):
    if base in PRIMITIVES:
        return PRIMITIVES[base]
    owner, name = base.split("/") if "/" in base else (pkg, base)
    includes.add(f"{owner}/msg/{name}.idl")
    return f"{owner}::msg::{name}"


def convert(pkg, name, text):
    includes, fields, constants = set(), [], []
    for raw in text.splitlines():
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        m = re.fullmatch(r"(\S+)\s+([A-Z][A-Z0-9_]*)\s*=\s*(\S+)", line)
        if m:
            constants.append((PRIMITIVES[m.group(1)], m.group(2), m.group(3)))
            continue
        # A bounded string (string<=N) is IDL's string<N>.
        m = re.fullmatch(r"([\w/]+)(?:<=(\d+))?(\[(\d*)\])?\s+(\w+)(\s+.*)?", line)
        if not m:
            sys.exit(f"{pkg}/msg/{name}.msg: cannot read '{raw}'")
        t = idl_type(pkg, m.group(1), includes)
        if m.group(2):
            t = f"{t}<{m.group(2)}>"
        if m.group(3) is None:
            fields.append(f"      {t} {m.group(5)};")
        elif m.group(4):
            fields.append(f"      {t} {m.group(5)}[{m.group(4)}];")
        else:
            fields.append(f"      sequence<{t}> {m.group(5)};")
    guard = f"{pkg}__msg__{name}__idl".upper()
    out = [f"#ifndef {guard}", f"#define {guard}"]
    out += [f'#include "{i}"' for i in sorted(includes)]
    out += [f"module {pkg} {{", "  module msg {"]
    if constants:
        out.append(f"    module {name}_Constants {{")
        out += [f"      const {t} {n} = {v};" for t, n, v in constants]
        out.append("    };")
    out += [f"    struct {name} {{"] + fields + ["    };", "  };", "};", "#endif", ""]
    return "\n".join(out)


def main():
    out_dir = sys.argv[1]
    for pkg_dir in sys.argv[2:]:
        pkg = os.path.basename(os.path.normpath(pkg_dir))
        for f in sorted(os.listdir(os.path.join(pkg_dir, "msg"))):
            if not f.endswith(".msg"):
                continue
            name = f[:-4]
            with open(os.path.join(pkg_dir, "msg", f)) as src:
                idl = convert(pkg, name, src.read())
            os.makedirs(os.path.join(out_dir, pkg, "msg"), exist_ok=True)
            with open(os.path.join(out_dir, pkg, "msg", name + ".idl"), "w") as dst:
                dst.write(idl)


if __name__ == "__main__":
    main()
