#!/usr/bin/env node
// Independent check of a bcnav MCAP recording with the Foxglove JavaScript libraries (not the
// project's own reader): opens FILE with @mcap/core's indexed reader (so footer, summary,
// chunk indexes and chunk CRCs must be right), parses every channel's "omgidl" schema with
// @foxglove/omgidl-parser and decodes EVERY message's CDR bytes with
// @foxglove/omgidl-serialization.
//
//   node check_mcap.mjs FILE [--expect EXPECT.json]
//
// EXPECT.json: {"counts": {"bcnav/scan": 3, ...},              (optional; exact per topic)
//               "messages": [{"topic": "bcnav/scan", "seq": 5,  (found by header.seq)
//                             "fields": {"header.stamp_ns": 250000000, "ranges_m.0": 1.25}}]}
// Field paths are dotted; a number indexes an array. Non-integer numbers compare with a
// relative tolerance of 1e-6 (float32 fields); integers compare exactly, also against 64-bit
// fields that decode as BigInt (give a 64-bit value beyond 2^53 as a decimal string).
//
// Exit status: 0 all decoded and as expected, 1 a check failed (named on stderr), 2 usage or
// the file cannot be opened as an indexed MCAP.
import { open } from "node:fs/promises";
import { readFileSync } from "node:fs";
import { McapIndexedReader } from "@mcap/core";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import { decompress as zstdDecompress } from "fzstd";
import lz4 from "lz4js";

function usage(msg) {
  if (msg) console.error(`check_mcap: ${msg}`);
  console.error("usage: node check_mcap.mjs FILE [--expect EXPECT.json]");
  process.exit(2);
}

const args = process.argv.slice(2);
let file;
let expectPath;
for (let i = 0; i < args.length; ++i) {
  if (args[i] === "--expect") {
    expectPath = args[++i];
    if (!expectPath) usage("--expect needs a file");
  } else if (!file) {
    file = args[i];
  } else {
    usage(`unexpected argument ${args[i]}`);
  }
}
if (!file) usage("no FILE");

let expect = { counts: undefined, messages: [] };
if (expectPath) {
  try {
    expect = { messages: [], ...JSON.parse(readFileSync(expectPath, "utf8")) };
  } catch (e) {
    usage(`cannot read ${expectPath}: ${e.message}`);
  }
}

// The chunk compressions MCAP names; both decoders are pure JS, independent of libzstd/liblz4.
const decompressHandlers = {
  zstd: (buffer, size) => {
    const out = zstdDecompress(buffer, new Uint8Array(Number(size)));
    if (out.length !== Number(size)) throw new Error(`zstd: ${out.length} bytes, expected ${size}`);
    return out;
  },
  lz4: (buffer, size) => {
    const out = new Uint8Array(Number(size));
    const n = lz4.decompressFrame(buffer, out);
    if (n !== Number(size)) throw new Error(`lz4: ${n} bytes, expected ${size}`);
    return out;
  },
};

const failures = [];
function fail(msg) {
  failures.push(msg);
  console.error(`check_mcap: ${msg}`);
}

let handle;
let reader;
try {
  handle = await open(file, "r");
  const readable = {
    size: async () => BigInt((await handle.stat()).size),
    read: async (offset, size) => {
      const buf = new Uint8Array(Number(size));
      const { bytesRead } = await handle.read(buf, 0, Number(size), Number(offset));
      if (bytesRead !== Number(size)) throw new Error(`short read at ${offset}`);
      return buf;
    },
  };
  reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
} catch (e) {
  console.error(`check_mcap: ${file}: not a readable indexed MCAP file: ${e.message}`);
  process.exit(2);
}

// One MessageReader per channel, from its schema.
const readers = new Map();
for (const [id, channel] of reader.channelsById) {
  const schema = reader.schemasById.get(channel.schemaId);
  if (!schema) {
    fail(`topic ${channel.topic}: channel ${id} has no schema`);
    continue;
  }
  if (schema.encoding !== "omgidl" || channel.messageEncoding !== "cdr") {
    fail(`topic ${channel.topic}: schema encoding ${schema.encoding}, message encoding ` +
         `${channel.messageEncoding}; expected omgidl and cdr`);
    continue;
  }
  try {
    const text = new TextDecoder().decode(schema.data);
    readers.set(id, new MessageReader(schema.name, parseIDL(text)));
  } catch (e) {
    fail(`topic ${channel.topic}: schema ${schema.name} does not parse: ${e.message}`);
  }
}

const get = (obj, path) => {
  let v = obj;
  for (const part of path.split(".")) {
    if (v === undefined || v === null) return undefined;
    v = v[/^\d+$/.test(part) ? Number(part) : part];
  }
  return v;
};

const show = (v) => (typeof v === "bigint" ? `${v}n` : JSON.stringify(v));

function equal(expected, got) {
  if (typeof got === "bigint") {
    if (typeof expected === "string") return String(got) === expected;
    return typeof expected === "number" && Number.isInteger(expected) && BigInt(expected) === got;
  }
  if (typeof expected === "number" && typeof got === "number") {
    if (Number.isInteger(expected) && Number.isInteger(got)) return expected === got;
    const scale = Math.max(Math.abs(expected), Math.abs(got));
    return Math.abs(expected - got) <= 1e-6 * scale;
  }
  return expected === got;
}

// Wanted messages by topic and header.seq.
const wanted = new Map();
for (const m of expect.messages) wanted.set(`${m.topic}\u0000${m.seq}`, { ...m, found: false });

const counts = new Map();
try {
  for await (const msg of reader.readMessages()) {
    const channel = reader.channelsById.get(msg.channelId);
    const topic = channel ? channel.topic : `channel ${msg.channelId}`;
    counts.set(topic, (counts.get(topic) ?? 0) + 1);
    const r = readers.get(msg.channelId);
    if (!r) continue;  // already reported
    let decoded;
    try {
      decoded = r.readMessage(msg.data);
    } catch (e) {
      fail(`topic ${topic}: message ${msg.sequence} (log time ${msg.logTime}) does not ` +
           `decode: ${e.message}`);
      continue;
    }
    const seq = get(decoded, "header.seq");
    const w = wanted.get(`${topic}\u0000${seq}`);
    if (!w) continue;
    w.found = true;
    for (const [path, expected] of Object.entries(w.fields ?? {})) {
      const got = get(decoded, path);
      if (!equal(expected, got)) {
        fail(`topic ${topic}: seq ${seq}: field ${path}: expected ${show(expected)}, ` +
             `got ${show(got)}`);
      }
    }
  }
} catch (e) {
  fail(`${file}: reading messages failed: ${e.message}`);
}
await handle.close();

for (const [topic, n] of [...counts].sort()) console.log(`${topic}: ${n} messages`);
for (const [topic, n] of Object.entries(expect.counts ?? {})) {
  const got = counts.get(topic) ?? 0;
  if (got !== n) fail(`topic ${topic}: expected ${n} messages, got ${got}`);
}
for (const w of wanted.values()) {
  if (!w.found) fail(`topic ${w.topic}: no message with header.seq ${w.seq}`);
}
if (failures.length > 0) {
  console.error(`check_mcap: ${file}: ${failures.length} check(s) failed`);
  process.exit(1);
}
console.log(`check_mcap: ${file}: every message decoded`);
