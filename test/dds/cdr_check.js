// The CDR of the DDS transport's samples against an independent ROS 2 serializer
// (@foxglove/rosmsg2-serialization, the definitions parsed from the .msg text by
// @foxglove/rosmsg): for every case, the bytes Cyclone DDS made must equal what the
// independent writer makes of the same values, and the independent reader must read the values
// back from Cyclone's bytes.
//   node cdr_check.js CASES.json MSG_DIR...     (cases: [{type, values, hex}], type pkg/msg/Name)
// Prints one line per case and exits 1 if any differs.
"use strict";
const fs = require("fs");
const path = require("path");
const { parse } = require("@foxglove/rosmsg");
const { MessageReader, MessageWriter } = require("@foxglove/rosmsg2-serialization");

const PRIMITIVES = new Set(["bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16",
  "uint16", "int32", "uint32", "int64", "uint64", "string", "wstring"]);

const [casesFile, ...msgDirs] = process.argv.slice(2);

// pkg/Name -> .msg text, with every complex type made pkg/Name.
function msgText(pkg, name) {
  for (const dir of msgDirs) {
    const f = path.join(dir, pkg, "msg", name + ".msg");
    if (!fs.existsSync(f)) continue;
    return fs.readFileSync(f, "utf8").split("\n").map((line) => {
      const m = line.match(/^(\s*)([A-Za-z][\w/]*)((?:\[\d*\])?\s+.*)$/);
      if (!m || PRIMITIVES.has(m[2]) || m[2].includes("/")) return line;
      return m[1] + pkg + "/" + m[2] + m[3];
    }).join("\n");
  }
  throw new Error(`no ${pkg}/msg/${name}.msg in ${msgDirs.join(", ")}`);
}

// The definition with its dependencies, as ROS 2 bags store it.
function definition(type) {
  const [pkg, , name] = type.split("/");
  const seen = new Set([`${pkg}/${name}`]);
  const parts = [msgText(pkg, name)];
  for (let i = 0; i < parts.length; ++i) {
    for (const m of parts[i].matchAll(/^\s*([a-z]\w*)\/(\w+)(?:\[\d*\])?\s/gm)) {
      const dep = `${m[1]}/${m[2]}`;
      if (seen.has(dep)) continue;
      seen.add(dep);
      parts.push(msgText(m[1], m[2]));
      parts[parts.length - 1] = `MSG: ${dep}\n` + parts[parts.length - 1];
    }
  }
  return parts.join("\n" + "=".repeat(80) + "\n");
}

// 64-bit integers travel as JSON numbers; the serializer takes them as BigInt.
function withBigInts(value, typeName, defs) {
  const def = defs.find((d) => (d.name ?? "") === typeName) ?? defs[0];
  const out = {};
  for (const f of def.definitions) {
    if (f.isConstant) continue;
    const v = value[f.name];
    const one = (x) => (f.isComplex ? withBigInts(x, f.type, defs)
      : f.type === "uint64" || f.type === "int64" ? BigInt(x) : x);
    out[f.name] = f.isArray ? v.map(one) : one(v);
  }
  return out;
}

function plain(v) {
  if (typeof v === "bigint") return v.toString();
  if (ArrayBuffer.isView(v)) return Array.from(v).map(plain);
  if (Array.isArray(v)) return v.map(plain);
  if (v && typeof v === "object") {
    const o = {};
    for (const k of Object.keys(v)) o[k] = plain(v[k]);
    return o;
  }
  return typeof v === "number" ? v : v;
}

// Keys in a fixed order, so that two objects of the same fields compare as text.
function canonical(v) {
  if (Array.isArray(v)) return v.map(canonical);
  if (v && typeof v === "object") {
    const o = {};
    for (const k of Object.keys(v).sort()) o[k] = canonical(v[k]);
    return o;
  }
  return v;
}

// Cyclone pads the payload to a multiple of 4 and says how many bytes it added in the low two
// bits of the encapsulation options (DDS-XTypes 1.3, 7.6.3.1.2); the independent writer adds
// none. Both are valid CDR of the same sample: the padding is left out before comparing.
function unpadded(hex) {
  const pad = parseInt(hex.slice(6, 8), 16) & 3;
  return hex.slice(0, 4) + "0000" + hex.slice(8, hex.length - 2 * pad);
}

let failed = 0;
for (const c of JSON.parse(fs.readFileSync(casesFile, "utf8"))) {
  const defs = parse(definition(c.type), { ros2: true });
  const values = withBigInts(c.values, defs[0].name, defs);
  const independent = Buffer.from(new MessageWriter(defs).writeMessage(values)).toString("hex");
  const back = plain(new MessageReader(defs).readMessage(Buffer.from(c.hex, "hex")));
  const bytesEqual = unpadded(independent) === unpadded(c.hex);
  const valuesEqual =
    JSON.stringify(canonical(back)) === JSON.stringify(canonical(plain(values)));
  if (!bytesEqual || !valuesEqual) ++failed;
  console.log(JSON.stringify({ type: c.type, bytes: c.hex.length / 2, bytesEqual, valuesEqual,
    ...(bytesEqual ? {} : { cyclone: c.hex, independent }),
    ...(valuesEqual ? {} : { read: back, written: plain(values) }) }));
}
process.exit(failed ? 1 : 0);
