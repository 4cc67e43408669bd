// The independent MAVLink peer of the conformance tests: node-mavlink 2.3.0 (npm), driven by
// test_node_mavlink.cpp. Our own messages are registered with node-mavlink from the JSON the generator
// writes from protocol/dialect/skytrack.xml (id, CRC_EXTRA, fields with wire offsets); standard messages
// use node-mavlink's own definitions.
//
//   node peer.js decode DIALECT_JSON KEY_HEX FILE   frames in FILE -> one JSON line per packet (stdout)
//   node peer.js encode DIALECT_JSON KEY_HEX        JSON lines (stdin, skytrack-mav's form) -> frames (stdout)
'use strict';
const fs = require('fs');
const { Readable } = require('stream');
const mav = require('node-mavlink');
const { MavLinkData, MavLinkPacketField } = require('mavlink-mappings');

const SIZES = { int8_t: 1, uint8_t: 1, char: 1, uint8_t_mavlink_version: 1, int16_t: 2, uint16_t: 2,
  int32_t: 4, uint32_t: 4, float: 4, int64_t: 8, uint64_t: 8, double: 8 };

function loadDialect(path) {
  const dialect = JSON.parse(fs.readFileSync(path, 'utf8'));
  const registry = { ...mav.minimal.REGISTRY, ...mav.common.REGISTRY };
  const byName = {};
  for (const m of dialect.messages) {
    if (m.id < 60000) continue;  // standard: node-mavlink's own definition
    class Custom extends MavLinkData {}
    Custom.MSG_ID = m.id;
    Custom.MSG_NAME = m.name;
    Custom.PAYLOAD_LENGTH = m.max_len;
    Custom.MAGIC_NUMBER = m.crc_extra;
    Custom.FIELDS = m.fields.map(f => new MavLinkPacketField(f.name, f.name, f.offset, f.extension,
      SIZES[f.type], f.array_length ? `${f.type}[]` : f.type, '', f.array_length));
    registry[m.id] = Custom;
    mav.registerCustomMessageMagicNumber(String(m.id), m.crc_extra);
  }
  for (const clazz of Object.values(registry)) byName[clazz.MSG_NAME] = clazz;
  return { registry, byName };
}

function jsonValue(v) {
  if (typeof v === 'bigint') return v.toString();
  if (Array.isArray(v)) return v.map(jsonValue);
  if (typeof v === 'number' && !Number.isFinite(v)) return null;
  return v;
}

function decode(dialectPath, keyHex, file) {
  const { registry } = loadDialect(dialectPath);
  const key = Buffer.from(keyHex, 'hex');
  const splitter = new mav.MavLinkPacketSplitter();
  const parser = Readable.from([fs.readFileSync(file)]).pipe(splitter).pipe(new mav.MavLinkPacketParser());
  parser.on('data', packet => {
    const h = packet.header;
    const clazz = registry[h.msgid];
    const out = { msgid: h.msgid, name: clazz ? clazz.MSG_NAME : null, version: h.magic === 0xFD ? 2 : 1,
      sysid: h.sysid, compid: h.compid, seq: h.seq, len: h.payloadLength, signed: !!packet.signature };
    if (packet.signature) {
      out.signature_ok = packet.signature.matches(key);
      out.link_id = packet.signature.linkId;
      out.timestamp = packet.signature.timestamp;
    }
    if (clazz) {
      const data = packet.protocol.data(packet.payload, clazz);
      out.fields = {};
      for (const f of clazz.FIELDS) out.fields[f.source] = jsonValue(data[f.name]);
    }
    process.stdout.write(JSON.stringify(out) + '\n');
  });
  parser.on('end', () => {
    process.stderr.write(JSON.stringify({ valid: splitter.validPackages, invalid: splitter.invalidPackages,
      unknown: splitter.unknownPackagesCount }) + '\n');
  });
}

function nodeValue(field, v) {
  const base = field.type.replace('[]', '');
  const one = x => {
    if (x === null) return NaN;
    if (base === 'uint64_t' || base === 'int64_t') return BigInt(x);
    return x;
  };
  if (field.type === 'char[]') return v;
  if (field.type.endsWith('[]')) {
    const arr = new Array(field.length).fill(base.endsWith('64_t') ? 0n : 0);
    v.forEach((x, i) => { arr[i] = one(x); });
    return arr;
  }
  return one(v);
}

function encode(dialectPath, keyHex) {
  const { byName } = loadDialect(dialectPath);
  const key = Buffer.from(keyHex, 'hex');
  const lines = fs.readFileSync(0, 'utf8').split('\n').filter(l => l.trim() !== '');
  const out = [];
  for (const line of lines) {
    const spec = JSON.parse(line);
    const clazz = byName[spec.name];
    if (!clazz) throw new Error(`unknown message ${spec.name}`);
    const msg = new clazz();
    for (const f of clazz.FIELDS) {
      const zero = f.type.endsWith('[]') ? (f.type === 'char[]' ? '' : new Array(f.length).fill(0))
        : (f.type.endsWith('64_t') ? 0n : 0);
      msg[f.name] = zero;
      if (f.type === 'uint8_t_mavlink_version') msg[f.name] = 3;
    }
    for (const [name, value] of Object.entries(spec.fields || {})) {
      const f = clazz.FIELDS.find(x => x.source === name);
      if (!f) throw new Error(`${spec.name} has no field ${name}`);
      msg[f.name] = nodeValue(f, value);
    }
    const h = spec.header || {};
    let buf;
    if (h.version === 1) {
      buf = new mav.MavLinkProtocolV1(h.sysid, h.compid).serialize(msg, h.seq);
    } else if (h.signed) {
      const protocol = new mav.MavLinkProtocolV2(h.sysid, h.compid, mav.MavLinkProtocolV2.IFLAG_SIGNED);
      buf = protocol.sign(protocol.serialize(msg, h.seq), h.link_id, key, h.timestamp_ms);
    } else {
      buf = new mav.MavLinkProtocolV2(h.sysid, h.compid).serialize(msg, h.seq);
    }
    out.push(buf);
  }
  process.stdout.write(Buffer.concat(out));
}

const [cmd, ...args] = process.argv.slice(2);
if (cmd === 'decode' && args.length === 3) decode(...args);
else if (cmd === 'encode' && args.length === 2) encode(...args);
else {
  process.stderr.write('usage: peer.js decode DIALECT_JSON KEY_HEX FILE | encode DIALECT_JSON KEY_HEX\n');
  process.exit(2);
}
