// Reads every MCAP sample with Foxglove's own reader, McapIndexedReader from
// @mcap/core (file access from @mcap/nodejs, zstd/lz4 from @mcap/support), and
// checks what Foxglove needs to open the file and seek in it: summary with
// statistics, chunk and message indexes, message counts equal to the
// statistics, every message JSON valid against its channel's schema (ajv),
// every foxglove.* message also valid against the *official* JSON Schema from
// @foxglove/schemas, log times non-decreasing per channel in file order
// (McapStreamReader), and the case metadata and attachment. A real run's log
// (run-*.mcap with a /scene) must also hold the topics Foxglove panels use:
// /train, /tf (foxglove.FrameTransforms, one frame per car box of /scene),
// /log (foxglove.Log), bending rotation on every bridge point, and the
// `indices` metadata.
//
// Usage: node check_mcap.mjs [DIR]   (DIR defaults to $MONORAIL_MCAP_SAMPLES,
// then <repo>/target/mcap-samples). scripts/test.sh runs it after cargo test.

import assert from "node:assert/strict";
import { open, readFile, readdir } from "node:fs/promises";
import { createRequire } from "node:module";
import path from "node:path";
import test from "node:test";
import { fileURLToPath } from "node:url";

import { McapIndexedReader, McapStreamReader, McapWriter, TempBuffer } from "@mcap/core";
import { FileHandleReadable } from "@mcap/nodejs";
import { loadDecompressHandlers } from "@mcap/support";
import Ajv from "ajv";

const require = createRequire(import.meta.url);
const official = require("@foxglove/schemas/jsonschema");

const here = path.dirname(fileURLToPath(import.meta.url));
const dir = path.resolve(
  process.argv[2] ??
    process.env.MONORAIL_MCAP_SAMPLES ??
    path.join(here, "..", "..", "target", "mcap-samples"),
);

let files = [];
try {
  files = (await readdir(dir))
    .filter((f) => f.endsWith(".mcap"))
    .sort()
    .map((f) => path.join(dir, f));
} catch {
  files = [];
}

const decompressHandlers = await loadDecompressHandlers();
const decoder = new TextDecoder("utf-8", { fatal: true });
// Our schemas are checked in strict mode (unknown keywords are errors); the
// official ones are taken as published.
const ajvOurs = new Ajv({ allErrors: true, strict: true });
const ajvOfficial = new Ajv({ allErrors: true, strict: false });
const officialValidators = new Map();
let foxgloveMessages = 0;
let realRuns = 0;

function officialValidator(name) {
  if (!officialValidators.has(name)) {
    const schema = official[name.replace(/^foxglove\./, "")];
    assert.ok(schema, `${name} is not a type in @foxglove/schemas`);
    assert.equal(schema.title, name);
    officialValidators.set(name, ajvOfficial.compile(schema));
  }
  return officialValidators.get(name);
}

function explain(validate) {
  return ajvOurs.errorsText(validate.errors, { separator: "; " });
}

// Everything the indexed reader can check; returns the message count.
async function checkIndexed(readable) {
  const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
  const stats = reader.statistics;
  assert.ok(stats, "no statistics record in the summary");
  assert.ok(reader.chunkIndexes.length > 0, "no chunk index");
  assert.equal(BigInt(reader.chunkIndexes.length), BigInt(stats.chunkCount));
  for (const ci of reader.chunkIndexes) {
    assert.ok(ci.messageIndexOffsets.size > 0, `chunk at ${ci.chunkStartOffset} has no message index`);
  }

  const validators = new Map();
  for (const [id, schema] of reader.schemasById) {
    assert.equal(schema.encoding, "jsonschema", schema.name);
    const doc = JSON.parse(decoder.decode(schema.data));
    validators.set(id, {
      name: schema.name,
      ours: ajvOurs.compile(doc),
      official: schema.name.startsWith("foxglove.") ? officialValidator(schema.name) : undefined,
    });
  }

  const counts = new Map();
  const topics = new Map();
  for await (const msg of reader.readMessages({ validateCrcs: true })) {
    const channel = reader.channelsById.get(msg.channelId);
    assert.ok(channel, `message on unknown channel ${msg.channelId}`);
    assert.equal(channel.messageEncoding, "json", channel.topic);
    assert.equal(msg.logTime, msg.publishTime, channel.topic);
    const v = validators.get(channel.schemaId);
    assert.ok(v, `${channel.topic} has no schema`);
    const data = JSON.parse(decoder.decode(msg.data));
    assert.ok(v.ours(data), `${channel.topic} @ ${msg.logTime} ns vs ${v.name}: ${explain(v.ours)}`);
    if (v.official) {
      assert.ok(
        v.official(data),
        `${channel.topic} @ ${msg.logTime} ns vs official ${v.name}: ${explain(v.official)}`,
      );
      foxgloveMessages += 1;
    }
    counts.set(msg.channelId, (counts.get(msg.channelId) ?? 0n) + 1n);
    if (!topics.has(channel.topic)) {
      topics.set(channel.topic, { schema: v.name, first: data });
    }
  }
  const expected = new Map([...stats.channelMessageCounts].map(([k, n]) => [k, BigInt(n)]));
  assert.deepEqual(counts, expected, "message counts differ from the statistics");
  const total = [...counts.values()].reduce((a, b) => a + b, 0n);
  assert.equal(total, BigInt(stats.messageCount));

  const metadata = new Map();
  for await (const m of reader.readMetadata()) {
    metadata.set(m.name, m.metadata);
  }
  assert.ok(metadata.get("case")?.size > 0, "no 'case' metadata");
  assert.equal(metadata.get("monorail-vbi")?.get("input_hash")?.length, 64, "no input hash");
  const attachments = [];
  for await (const a of reader.readAttachments({ validateCrcs: true })) {
    attachments.push(a);
  }
  const toml = attachments.filter((a) => a.name === "case.toml");
  assert.equal(toml.length, 1, "no case.toml attachment");
  assert.equal(toml[0].mediaType, "application/toml");
  return { total, topics, metadata };
}

// The topics of a full log of a real run (tests/run_log_topics.rs writes
// run-chongqing.mcap).
function checkRunTopics({ topics, metadata }) {
  const train = topics.get("/train");
  assert.ok(train, "no /train topic");
  assert.equal(typeof train.first.position_m, "number");
  assert.equal(typeof train.first.speed_mps, "number");
  const tf = topics.get("/tf");
  assert.ok(tf, "no /tf topic");
  assert.equal(tf.schema, "foxglove.FrameTransforms");
  const cars = topics.get("/scene").first.entities.filter((e) => e.id.startsWith("car/"));
  assert.deepEqual(
    tf.first.transforms.map((t) => t.child_frame_id),
    cars.map((e) => e.id.slice("car/".length)),
    "one frame per car box",
  );
  assert.ok(tf.first.transforms.every((t) => t.parent_frame_id === "world"));
  const ids = topics.get("/scene").first.entities.map((e) => e.id);
  assert.ok(ids.includes("piers") && ids.includes("ground"), `scene entities ${ids}`);
  const log = topics.get("/log");
  assert.ok(log, "no /log topic (the run has warnings)");
  assert.equal(log.schema, "foxglove.Log");
  const points = [...topics.keys()].filter((t) => t.startsWith("/bridge/"));
  assert.ok(points.length > 0, "no bridge points");
  for (const p of points) {
    assert.equal(typeof topics.get(p).first.rotation_rad, "number", `${p}.rotation_rad`);
  }
  assert.ok(metadata.get("indices")?.has("n_fail"), "no 'indices' metadata");
}

// File order, as a streaming consumer sees it: log times per channel.
async function checkStreamed(bytes) {
  const reader = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  reader.append(bytes);
  const last = new Map();
  let messages = 0n;
  let footer = false;
  for (let rec; (rec = reader.nextRecord()); ) {
    if (rec.type === "Message") {
      const prev = last.get(rec.channelId) ?? 0n;
      assert.ok(rec.logTime >= prev, `channel ${rec.channelId}: time went back at ${rec.logTime} ns`);
      last.set(rec.channelId, rec.logTime);
      messages += 1n;
    } else if (rec.type === "Footer") {
      footer = true;
    }
  }
  assert.ok(reader.done(), "the stream reader did not reach the end magic");
  assert.ok(footer, "no footer");
  return messages;
}

test(`MCAP samples exist in ${dir}`, () => {
  assert.ok(
    files.length > 0,
    `no .mcap files in ${dir}: run cargo test (tests/mcap_samples.rs writes them) first`,
  );
});

for (const file of files) {
  test(path.basename(file), async () => {
    const handle = await open(file, "r");
    let indexed;
    try {
      indexed = await checkIndexed(new FileHandleReadable(handle));
    } finally {
      await handle.close();
    }
    const streamed = await checkStreamed(await readFile(file));
    assert.equal(streamed, indexed.total, "streamed and indexed message counts differ");
    if (path.basename(file).startsWith("run-") && indexed.topics.has("/scene")) {
      checkRunTopics(indexed);
      realRuns += 1;
    }
  });
}

test("foxglove.* messages were validated against the official schemas", { skip: files.length === 0 }, () => {
  assert.ok(foxgloveMessages > 0, "no foxglove.* message in any sample");
});

test("a real run's full log was checked for its topics", { skip: files.length === 0 }, () => {
  assert.ok(realRuns > 0, "no run-*.mcap with a /scene in the samples (tests/run_log_topics.rs writes one)");
});

// The checker itself must be able to fail: small files written here with
// @mcap/core's McapWriter, one good and four each broken in one way.
const encoder = new TextEncoder();
const sceneEntity = {
  timestamp: { sec: 0, nsec: 0 },
  frame_id: "world",
  id: "car/c1",
  lifetime: { sec: 0, nsec: 0 },
  frame_locked: false,
  metadata: [],
  arrows: [],
  cubes: [],
  spheres: [],
  cylinders: [],
  lines: [],
  triangles: [],
  texts: [],
  models: [],
};
const flatSchema = {
  type: "object",
  properties: { t_s: { type: "number" }, x_m: { type: "number" } },
  required: ["t_s", "x_m"],
  additionalProperties: false,
};

async function buildFile({ entity = sceneEntity, x = 1.0, times = [0n, 1n], metadata = true } = {}) {
  const buffer = new TempBuffer();
  const writer = new McapWriter({ writable: buffer, useChunks: true, chunkSize: 256 });
  await writer.start({ profile: "", library: "check_mcap self-test" });
  const scene = await writer.registerSchema({
    name: "foxglove.SceneUpdate",
    encoding: "jsonschema",
    data: encoder.encode("{}"), // permissive: only the official schema can object
  });
  const flat = await writer.registerSchema({
    name: "test.Flat",
    encoding: "jsonschema",
    data: encoder.encode(JSON.stringify(flatSchema)),
  });
  const sceneCh = await writer.registerChannel({ topic: "/scene", schemaId: scene, messageEncoding: "json", metadata: new Map() });
  const flatCh = await writer.registerChannel({ topic: "/flat", schemaId: flat, messageEncoding: "json", metadata: new Map() });
  const json = (v) => encoder.encode(JSON.stringify(v));
  await writer.addMessage({ channelId: sceneCh, sequence: 0, logTime: 0n, publishTime: 0n, data: json({ deletions: [], entities: [entity] }) });
  for (const [i, t] of times.entries()) {
    const data = json({ t_s: Number(t) / 1e9, x_m: x });
    await writer.addMessage({ channelId: flatCh, sequence: i, logTime: t, publishTime: t, data });
  }
  if (metadata) {
    await writer.addMetadata({ name: "case", metadata: new Map([["a", "1"]]) });
    await writer.addMetadata({ name: "monorail-vbi", metadata: new Map([["input_hash", "0".repeat(64)]]) });
  }
  await writer.addAttachment({ name: "case.toml", mediaType: "application/toml", logTime: 0n, createTime: 0n, data: encoder.encode("a = 1\n") });
  await writer.end();
  return buffer;
}

async function checkBuffer(buffer) {
  await checkIndexed(buffer);
  await checkStreamed(buffer.get());
}

test("self-test: a well-formed file passes", async () => {
  await checkBuffer(await buildFile());
});

test("self-test: a SceneEntity without a required key fails the official schema", async () => {
  const { models, ...withoutModels } = sceneEntity;
  await assert.rejects(checkBuffer(await buildFile({ entity: withoutModels })), /official foxglove\.SceneUpdate/);
});

test("self-test: a non-numeric field fails its channel schema", async () => {
  await assert.rejects(checkBuffer(await buildFile({ x: "1.0" })), /vs test\.Flat/);
});

test("self-test: time going back on a channel fails", async () => {
  await assert.rejects(checkBuffer(await buildFile({ times: [5n, 4n] })), /time went back/);
});

test("self-test: a file without the case metadata fails", async () => {
  await assert.rejects(checkBuffer(await buildFile({ metadata: false })), /'case' metadata/);
});

test("self-test: a log without the run's topics fails the run check", async () => {
  const checked = await checkIndexed(await buildFile());
  assert.throws(() => checkRunTopics(checked), /no \/train topic/);
});
