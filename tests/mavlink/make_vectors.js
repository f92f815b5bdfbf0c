// Test vectors for vdock's MAVLink v2 codec, encoded by ArduPilot's node-mavlink (the npm
// package pinned in package.json / package-lock.json; test-only, never a runtime dependency).
//   cd tests/mavlink && npm ci && node make_vectors.js > vectors.txt
// One line per frame: NAME sysid compid seq field=value ... hex=<frame>. The C++ test
// (src/io/mavlink/mavlink_vectors_test.cc) builds the same message from the fields and
// compares its frame with the hex byte for byte, and decodes the hex back to the fields.
'use strict';
const { MavLinkProtocolV2, minimal, common } = require('node-mavlink');

const version = require('node-mavlink/package.json').version;
const mappings = require('mavlink-mappings/package.json').version;

// Each case: [class, sysid, compid, seq, fields]. Values are exact in float32 so that
// the text form is exact; each payload ends in a non-zero byte or shows the truncation.
const cases = [
  [minimal.Heartbeat, 255, 190, 0,
   { type: 6, autopilot: 8, baseMode: 0, customMode: 0, systemStatus: 4, mavlinkVersion: 3 }],
  [minimal.Heartbeat, 1, 1, 17,
   { type: 12, autopilot: 3, baseMode: 129, customMode: 2, systemStatus: 4, mavlinkVersion: 3 }],
  [common.ManualControl, 255, 190, 42,
   { target: 1, x: 250, y: -125, z: 500, r: -1000, buttons: 0 }],
  [common.ManualControl, 255, 190, 255,  // trailing zero fields are truncated
   { target: 1, x: 0, y: 0, z: 500, r: 0, buttons: 0 }],
  [common.CommandLong, 255, 190, 3,
   { targetSystem: 1, targetComponent: 1, command: 400, confirmation: 0,
     _param1: 1, _param2: 0, _param3: 0, _param4: 0, _param5: 0, _param6: 0, _param7: 0 }],
  [common.CommandLong, 255, 190, 4,
   { targetSystem: 1, targetComponent: 1, command: 176, confirmation: 1,
     _param1: 1, _param2: 2, _param3: 0, _param4: 0, _param5: 0, _param6: 0, _param7: 0 }],
  [common.CommandAck, 1, 1, 9, { command: 400, result: 0 }],
  [common.CommandAck, 1, 1, 10, { command: 176, result: 4 }],
  [common.SetMode, 255, 190, 5, { targetSystem: 1, baseMode: 1, customMode: 2 }],
  [common.Attitude, 1, 1, 100,
   { timeBootMs: 123456, roll: 0.015625, pitch: -0.03125, yaw: 1.5, rollspeed: 0.25,
     pitchspeed: -0.5, yawspeed: 0.125 }],
  [common.ScaledPressure, 1, 1, 101,
   { timeBootMs: 5000, pressAbs: 1013.25, pressDiff: 0.5, temperature: 2150,
     temperaturePressDiff: 0 }],
  [common.ScaledPressure2, 1, 1, 102,
   { timeBootMs: 5001, pressAbs: 1111.5, pressDiff: 0, temperature: 1875,
     temperaturePressDiff: 0 }],
  [common.VfrHud, 1, 1, 103,
   { airspeed: 0.25, groundspeed: 0.5, alt: -1.25, climb: -0.0625, heading: 270, throttle: 12 }],
  [common.LocalPositionNed, 1, 1, 104,
   { timeBootMs: 777, x: 1.5, y: -0.25, z: 1.125, vx: 0.0625, vy: -0.125, vz: 0.03125 }],
];

console.log(`# node-mavlink ${version}, mavlink-mappings ${mappings}; node ${process.version}`);
for (const [Clazz, sysid, compid, seq, fields] of cases) {
  const msg = new Clazz();
  Object.assign(msg, fields);
  const protocol = new MavLinkProtocolV2(sysid, compid);
  const frame = protocol.serialize(msg, seq);
  const text = Clazz.FIELDS.filter(f => f.source in fields || f.name in fields)
      .map(f => `${f.source}=${fields[f.name]}`).join(' ');
  console.log(`${Clazz.MSG_NAME} ${sysid} ${compid} ${seq} ${text} hex=${frame.toString('hex')}`);
}
