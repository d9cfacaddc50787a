// Prints every dataset of an HDF5 file as read by jsfive (pure JavaScript, the reader a
// browser-side viewer would use) as one JSON object {path: {"shape": [...], "values": [...]}},
// each value as text: numbers as JavaScript prints them, BigInt exactly, strings without the
// NUL padding of fixed-length strings (jsfive keeps it; a viewer strips it the same way).
// tests/python/compare_jsfive.py compares it with what h5py reads.
// Usage: node read_shard.cjs FILE.h5
const fs = require("fs");
const hdf5 = require("jsfive");

const path = process.argv[2];
const buf = fs.readFileSync(path);
const file = new hdf5.File(buf.buffer.slice(buf.byteOffset, buf.byteOffset + buf.byteLength), path);

const out = {};
function walk(group, prefix) {
  for (const name of group.keys) {
    const obj = group.get(name);
    const p = prefix ? prefix + "/" + name : name;
    if (obj instanceof hdf5.Group) walk(obj, p);
    else
      out[p] = {
        shape: obj.shape,
        values: Array.from(obj.value, (v) => (typeof v === "string" ? v.replace(/\0+$/, "") : String(v))),
      };
  }
}
walk(file, "");
process.stdout.write(JSON.stringify(out));
