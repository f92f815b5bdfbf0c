// Independent check of vdock's MAVLink traffic with ArduPilot's node-mavlink (test-only):
//   node check_capture.js CAPTURE [--expect-arm]
// CAPTURE: what `vdock dock --mavlink-capture FILE` wrote, one datagram a line:
// "<seconds> <hex>". node-mavlink splits and parses every datagram (its own CRC check with
// its own CRC_EXTRA tables) and this script checks:
//   - every datagram is exactly one MAVLink v2 frame with a good CRC, from system 255,
//     component 190, with consecutive sequence numbers (mod 256);
//   - only HEARTBEAT (0), COMMAND_LONG (76) and MANUAL_CONTROL (69) are sent;
//   - HEARTBEAT: type GCS (6), autopilot INVALID (8), about 1 Hz (intervals 0.8..1.2 s);
//   - MANUAL_CONTROL: at >= 10 Hz (95 % of the intervals <= 0.1 s after the first),
//     x, y, r within -1000..1000, z within 0..1000, target 1, the last one neutral
//     (0, 0, 500, 0);
//   - COMMAND_LONG: DO_SET_MODE (176) to custom mode 2 (ALT_HOLD) before the first
//     non-neutral MANUAL_CONTROL (the neutral stream starts at the connection); with
//     --expect-arm, an arm (400, param1 1) before it too and a disarm (400, param1 0) at
//     least 0.2 s after the last non-neutral MANUAL_CONTROL (neutral first); without it, no
//     arm command.
// Prints a JSON summary; exits 1 with the reasons on any failure.
'use strict';
const fs = require('fs');
const { MavLinkPacketSplitter, MavLinkPacketParser, minimal, common } = require('node-mavlink');

const args = process.argv.slice(2);
const file = args.find(a => !a.startsWith('--'));
const expectArm = args.includes('--expect-arm');
if (!file) { console.error('usage: node check_capture.js CAPTURE [--expect-arm]'); process.exit(2); }
const REGISTRY = { ...minimal.REGISTRY, ...common.REGISTRY };

const lines = fs.readFileSync(file, 'utf8').split('\n').filter(l => l.trim());
const failures = [];
const fail = msg => { if (failures.length < 20) failures.push(msg); };

// Parse each datagram on its own with node-mavlink's stream classes (synchronously: the
// splitter and parser are Transform streams; write() delivers 'data' events in order).
const packets = [];
let crcErrors = 0;
const splitter = new MavLinkPacketSplitter({}, { onCrcError: () => { crcErrors++; } });
const parser = new MavLinkPacketParser();
let current = null;
splitter.on('data', buf => parser.write(buf));
parser.on('data', packet => current.push(packet));

async function main() {
  for (const line of lines) {
    const [t, hex] = line.split(' ');
    current = [];
    splitter.write(Buffer.from(hex, 'hex'));
    await new Promise(r => setImmediate(r));
    if (current.length !== 1) { fail(`t=${t}: ${current.length} frames in one datagram (${hex})`); continue; }
    const p = current[0];
    packets.push({ t: parseFloat(t), p, hex });
  }
  if (crcErrors) fail(`${crcErrors} frames with a bad CRC`);
  if (packets.length !== lines.length) fail(`${lines.length - packets.length} datagrams not parsed`);

  const byId = {};
  let lastSeq = null;
  const decoded = [];
  for (const { t, p } of packets) {
    const h = p.header;
    if (p.protocol.constructor.NAME !== 'MAV_V2') fail(`t=${t}: not MAVLink v2`);
    if (h.sysid !== 255 || h.compid !== 190) fail(`t=${t}: from ${h.sysid}/${h.compid}, expected 255/190`);
    if (lastSeq !== null && h.seq !== ((lastSeq + 1) & 0xff)) fail(`t=${t}: sequence ${h.seq} after ${lastSeq}`);
    lastSeq = h.seq;
    const clazz = REGISTRY[h.msgid];
    if (![0, 69, 76].includes(h.msgid)) { fail(`t=${t}: unexpected message id ${h.msgid}`); continue; }
    const data = p.protocol.data(p.payload, clazz);
    decoded.push({ t, id: h.msgid, data });
    (byId[h.msgid] = byId[h.msgid] || []).push({ t, data });
  }

  const intervals = list => list.slice(1).map((m, i) => m.t - list[i].t);
  const hb = byId[0] || [];
  const mc = byId[69] || [];
  const cmd = byId[76] || [];
  if (hb.length < 2) fail(`only ${hb.length} heartbeats`);
  for (const { t, data } of hb)
    if (data.type !== 6 || data.autopilot !== 8) fail(`t=${t}: heartbeat type ${data.type} autopilot ${data.autopilot}`);
  const hbi = intervals(hb);
  for (const d of hbi) if (d < 0.8 || d > 1.2) fail(`heartbeat interval ${d.toFixed(3)} s (expected ~1 s)`);
  if (mc.length < 10) fail(`only ${mc.length} MANUAL_CONTROL messages`);
  const mci = intervals(mc).sort((a, b) => a - b);
  const p95 = mci.length ? mci[Math.floor(0.95 * (mci.length - 1))] : 1e9;
  if (p95 > 0.1) fail(`MANUAL_CONTROL 95th-percentile interval ${p95.toFixed(3)} s > 0.1 s (< 10 Hz)`);
  for (const { t, data } of mc) {
    if (Math.abs(data.x) > 1000 || Math.abs(data.y) > 1000 || Math.abs(data.r) > 1000 ||
        data.z < 0 || data.z > 1000) fail(`t=${t}: MANUAL_CONTROL out of range ${JSON.stringify(data)}`);
    if (data.target !== 1) fail(`t=${t}: MANUAL_CONTROL target ${data.target}`);
  }
  const last = mc.length ? mc[mc.length - 1].data : null;
  if (last && (last.x !== 0 || last.y !== 0 || last.z !== 500 || last.r !== 0))
    fail(`last MANUAL_CONTROL not neutral: ${JSON.stringify(last)}`);
  const firstMc = mc.length ? mc[0].t : Infinity;
  const lastMc = mc.length ? mc[mc.length - 1].t : -Infinity;
  const isNeutral = d => d.x === 0 && d.y === 0 && d.z === 500 && d.r === 0;
  const firstCommand = (mc.find(m => !isNeutral(m.data)) || { t: Infinity }).t;
  const setMode = cmd.filter(c => c.data.command === 176);
  if (!setMode.some(c => c.data._param1 === 1 && c.data._param2 === 2 && c.t <= firstCommand))
    fail('no DO_SET_MODE to ALT_HOLD (custom mode 2) before the first non-neutral MANUAL_CONTROL');
  const arms = cmd.filter(c => c.data.command === 400 && c.data._param1 === 1);
  const disarms = cmd.filter(c => c.data.command === 400 && c.data._param1 === 0);
  if (expectArm) {
    if (!arms.length) fail('no arm command');
    else if (arms[0].t > firstCommand) fail('a non-neutral MANUAL_CONTROL before the arm command');
    if (!disarms.length) fail('no disarm command');
    else {
      const lastCommand = [...mc].reverse().find(m => !isNeutral(m.data));
      if (lastCommand && disarms[0].t < lastCommand.t + 0.2)
        fail('disarm less than 0.2 s after the last non-neutral MANUAL_CONTROL (neutral first)');
    }
  } else if (arms.length) {
    fail('armed without --arm');
  }
  const nonNeutral = mc.filter(m => !isNeutral(m.data)).length;
  const summary = {
    node_mavlink: require('node-mavlink/package.json').version,
    datagrams: lines.length, frames: packets.length,
    heartbeats: hb.length, manual_control: mc.length, manual_control_non_neutral: nonNeutral,
    command_long: cmd.map(c => [c.data.command, c.data._param1, c.data._param2]),
    heartbeat_interval_s: hbi.length ? [Math.min(...hbi), Math.max(...hbi)] : null,
    manual_control_rate_hz: mc.length > 1 ? (mc.length - 1) / (lastMc - firstMc) : 0,
    manual_control_p95_interval_s: p95,
    failures,
  };
  console.log(JSON.stringify(summary));
  process.exit(failures.length ? 1 : 0);
}
main().catch(e => { console.error(e); process.exit(1); });
