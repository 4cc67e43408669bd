// A standard MAVLink peer built on node-mavlink 2.3.0 (the independent implementation), driving the real
// skytrack-payload over UDP on 127.0.0.1 with common.xml messages only. Two roles:
//
//   node standard_peer.js manager UP_PORT DOWN_PORT PITCH_DEG YAW_DEG SECONDS
//       an autopilot's gimbal manager (ArduPilot AP_Mount / PX4 gimbal style, system 1 component 1): asks for
//       GIMBAL_DEVICE_INFORMATION and streams GIMBAL_DEVICE_SET_ATTITUDE at 10 Hz to component 154
//   node standard_peer.js relay UP_PORT DOWN_PORT GCS_REQUESTS MORE_REQUESTS SECONDS
//       the same manager carrying out a gimbal manager client's requests: DO_GIMBAL_MANAGER_CONFIGURE is
//       acknowledged, each GIMBAL_MANAGER_SET_PITCHYAW for device 154 becomes a GIMBAL_DEVICE_SET_ATTITUDE (angles
//       as a quaternion, rates as angular velocity); until GCS_REQUESTS requests came it also beats as a ground
//       station (system 255, same socket), then falls silent, so the payload loses its ground link; it stops
//       after MORE_REQUESTS further requests, or after SECONDS
//   node standard_peer.js camera UP_PORT DOWN_PORT RECT_FILE SECONDS
//       a ground station's camera client (QGroundControl style, system 255 component 190): REQUEST_MESSAGE
//       CAMERA_INFORMATION, CAMERA_TRACK_RECTANGLE as COMMAND_LONG, later CAMERA_TRACK_POINT as COMMAND_INT,
//       then CAMERA_STOP_TRACKING. The rectangle (X0 Y0 X1 Y1, normalised) is read from RECT_FILE when it is
//       sent: the box an operator draws on the video now, not when this process started
//
// Every message it receives that matters to the test is printed as one JSON line on stdout (with the time in
// seconds since start and the link it came on); the C++ test decides pass or fail.
'use strict';
const dgram = require('dgram');
const mav = require('node-mavlink');

const REGISTRY = { ...mav.minimal.REGISTRY, ...mav.common.REGISTRY };
const t0 = Date.now();
const now = () => (Date.now() - t0) / 1000;
const print = o => process.stdout.write(JSON.stringify({ t: now(), ...o }) + '\n');
const deg = r => r * 180 / Math.PI;
const rad = d => d * Math.PI / 180;

function listen(socket, link, onMessage) {
  const splitter = new mav.MavLinkPacketSplitter();
  const parser = splitter.pipe(new mav.MavLinkPacketParser());
  parser.on('data', packet => {
    const clazz = REGISTRY[packet.header.msgid];
    if (!clazz) return;
    onMessage(packet.protocol.data(packet.payload, clazz), packet.header, link);
  });
  socket.on('message', buf => splitter.write(buf));
}

function peer(sysid, compid, upPort, downPort, onMessage, ready) {
  const protocol = new mav.MavLinkProtocolV2(sysid, compid);
  let seq = 0;
  const up = dgram.createSocket('udp4');
  const down = dgram.createSocket('udp4');
  const send = msg => up.send(protocol.serialize(msg, seq++ & 255), upPort, '127.0.0.1');
  listen(up, 'uplink', onMessage);
  listen(down, 'downlink', onMessage);
  const raw = buf => up.send(buf, upPort, '127.0.0.1');  // someone else's frame from the same socket
  down.bind(downPort, '127.0.0.1', () => up.bind(0, '127.0.0.1', () => ready(send, () => { up.close(); down.close(); }, raw)));
}

function heartbeat(type, autopilot) {
  const h = new mav.minimal.Heartbeat();
  h.type = type;
  h.autopilot = autopilot;
  h.baseMode = 0;
  h.customMode = 0;
  h.systemStatus = mav.minimal.MavState.ACTIVE;
  h.mavlinkVersion = 3;
  return h;
}

function commandLong(target, component, command, params) {
  const c = new mav.common.CommandLong();
  c.targetSystem = target;
  c.targetComponent = component;
  c.command = command;
  c.confirmation = 0;
  ['_param1', '_param2', '_param3', '_param4', '_param5', '_param6', '_param7'].forEach((k, i) => { c[k] = params[i] ?? 0; });
  return c;
}

function commandInt(target, component, command, params, x, y, z) {
  const c = new mav.common.CommandInt();
  c.targetSystem = target;
  c.targetComponent = component;
  c.command = command;
  c.frame = mav.common.MavFrame.GLOBAL;
  c.current = 0;
  c.autocontinue = 0;
  ['_param1', '_param2', '_param3', '_param4'].forEach((k, i) => { c[k] = params[i] ?? 0; });
  c._param5 = x;
  c._param6 = y;
  c._param7 = z;
  return c;
}

// Pitch (up +) then yaw (right +) as a quaternion w, x, y, z: written out here independently of the payload.
function quaternion(pitch, yaw) {
  const cp = Math.cos(pitch / 2), sp = Math.sin(pitch / 2), cy = Math.cos(yaw / 2), sy = Math.sin(yaw / 2);
  return [cp * cy, -sp * sy, sp * cy, cp * sy];
}
function pitchYaw(q) {
  const [w, x, y, z] = q;
  return [Math.asin(Math.max(-1, Math.min(1, 2 * (w * y - z * x)))), Math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))];
}

function manager(upPort, downPort, pitchDeg, yawDeg, seconds) {
  const C = mav.common;
  let haveInfo = false;
  peer(1, 1, upPort, downPort, (m, h, link) => {
    if (m instanceof C.GimbalDeviceAttitudeStatus) {
      const [p, y] = pitchYaw(m.q);
      print({ msg: 'GIMBAL_DEVICE_ATTITUDE_STATUS', link, compid: h.compid, pitch_deg: deg(p), yaw_deg: deg(y),
        flags: m.flags, device_id: m.gimbalDeviceId, target_system: m.targetSystem, target_component: m.targetComponent });
    } else if (m instanceof C.GimbalDeviceInformation) {
      haveInfo = true;
      print({ msg: 'GIMBAL_DEVICE_INFORMATION', link, compid: h.compid, device_id: m.gimbalDeviceId, cap_flags: m.capFlags,
        pitch_min: m.pitchMin, pitch_max: m.pitchMax });
    } else if (m instanceof C.GimbalManagerStatus || m instanceof C.GimbalManagerInformation) {
      print({ msg: m.constructor.MSG_NAME, link, compid: h.compid });
    } else if (m instanceof C.CommandAck) {
      print({ msg: 'COMMAND_ACK', link, compid: h.compid, command: m.command, result: m.result });
    }
  }, (send, close) => {
    const q = quaternion(rad(pitchDeg), rad(yawDeg));
    // A manager asks for the device's information until it comes (the device may start later), as AP_Mount does.
    const ask = () => { if (!haveInfo) send(commandLong(1, 154, C.MavCmd.REQUEST_MESSAGE, [C.GimbalDeviceInformation.MSG_ID])); };
    ask();
    const asking = setInterval(ask, 1000);
    const timer = setInterval(() => {
      const s = new C.GimbalDeviceSetAttitude();
      s.targetSystem = 1;
      s.targetComponent = 154;
      s.flags = C.GimbalDeviceFlags.YAW_IN_VEHICLE_FRAME;
      s.q = q;
      s.angularVelocityX = NaN;
      s.angularVelocityY = NaN;
      s.angularVelocityZ = NaN;
      send(s);
    }, 100);
    const beat = setInterval(() => send(heartbeat(mav.minimal.MavType.QUADROTOR, mav.minimal.MavAutopilot.ARDUPILOTMEGA)), 1000);
    setTimeout(() => { clearInterval(timer); clearInterval(beat); clearInterval(asking); close(); }, seconds * 1000);
  });
}

function relay(upPort, downPort, gcsRequests, moreRequests, seconds) {
  const C = mav.common;
  let send = null;
  let requests = 0;
  let silent = null;  // stops the ground station's heartbeat
  let done = null;
  let closed = false;
  peer(1, 1, upPort, downPort, (m, h, link) => {
    if (closed) return;
    if (m instanceof C.CommandLong && m.command === C.MavCmd.DO_GIMBAL_MANAGER_CONFIGURE) {
      print({ msg: 'DO_GIMBAL_MANAGER_CONFIGURE', link, compid: h.compid, params: [m._param1, m._param2, m._param3, m._param4, m._param7] });
      const a = new C.CommandAck();
      a.command = m.command;
      a.result = C.MavResult.ACCEPTED;
      a.targetSystem = h.sysid;
      a.targetComponent = h.compid;
      send(a);
    } else if (m instanceof C.GimbalManagerSetPitchyaw) {
      print({ msg: 'GIMBAL_MANAGER_SET_PITCHYAW', link, sysid: h.sysid, compid: h.compid, target: [m.targetSystem, m.targetComponent],
        device_id: m.gimbalDeviceId, flags: m.flags, pitch: m.pitch, yaw: m.yaw, pitch_rate: m.pitchRate, yaw_rate: m.yawRate });
      if (++requests === gcsRequests) silent();
      if (requests === gcsRequests + moreRequests) { done(); return; }
      if (m.gimbalDeviceId !== 154 && m.gimbalDeviceId !== 0) return;
      const s = new C.GimbalDeviceSetAttitude();
      s.targetSystem = 1;
      s.targetComponent = 154;
      s.flags = C.GimbalDeviceFlags.YAW_IN_VEHICLE_FRAME;
      s.q = Number.isFinite(m.pitch) && Number.isFinite(m.yaw) ? quaternion(m.pitch, m.yaw) : [NaN, NaN, NaN, NaN];
      s.angularVelocityX = NaN;
      s.angularVelocityY = Number.isFinite(m.pitchRate) ? m.pitchRate : NaN;
      s.angularVelocityZ = Number.isFinite(m.yawRate) ? m.yawRate : NaN;
      send(s);
    } else if (m instanceof C.GimbalDeviceAttitudeStatus) {
      const [p, y] = pitchYaw(m.q);
      print({ msg: 'GIMBAL_DEVICE_ATTITUDE_STATUS', link, compid: h.compid, pitch_deg: deg(p), yaw_deg: deg(y) });
    } else if (m instanceof C.StatusText) {
      print({ msg: 'STATUSTEXT', link, compid: h.compid, text: m.text });
    }
  }, (sender, close, raw) => {
    send = sender;
    const gcs = new mav.MavLinkProtocolV2(255, 190);
    let gcsSeq = 0;
    const beat = setInterval(() => send(heartbeat(mav.minimal.MavType.QUADROTOR, mav.minimal.MavAutopilot.ARDUPILOTMEGA)), 1000);
    const gcsBeat = () => raw(gcs.serialize(heartbeat(mav.minimal.MavType.GCS, mav.minimal.MavAutopilot.INVALID), gcsSeq++ & 255));
    gcsBeat();
    const gcsBeats = setInterval(gcsBeat, 500);
    silent = () => { clearInterval(gcsBeats); print({ msg: 'GCS_SILENT' }); };
    let timeout = null;
    done = () => { if (closed) return; closed = true; clearInterval(beat); clearInterval(gcsBeats); clearTimeout(timeout); close(); };
    timeout = setTimeout(done, seconds * 1000);
  });
}

function camera(upPort, downPort, rectFile, seconds) {
  const C = mav.common;
  let phase = 'discover';
  peer(255, 190, upPort, downPort, (m, h, link) => {
    if (m instanceof C.CameraInformation) {
      print({ msg: 'CAMERA_INFORMATION', link, compid: h.compid, flags: m.flags });
    } else if (m instanceof C.CameraTrackingImageStatus) {
      if (link === 'downlink') print({ msg: 'CAMERA_TRACKING_IMAGE_STATUS', phase, status: m.trackingStatus, mode: m.trackingMode,
        rec: [m.recTopX, m.recTopY, m.recBottomX, m.recBottomY] });
    } else if (m instanceof C.CommandAck) {
      print({ msg: 'COMMAND_ACK', link, compid: h.compid, command: m.command, result: m.result });
    }
  }, (send, close) => {
    const beat = () => send(heartbeat(mav.minimal.MavType.GCS, mav.minimal.MavAutopilot.INVALID));
    beat();
    const beats = setInterval(beat, 1000);
    send(commandLong(1, 100, C.MavCmd.REQUEST_MESSAGE, [C.CameraInformation.MSG_ID]));
    setTimeout(() => send(commandLong(1, 100, C.MavCmd.REQUEST_MESSAGE, [C.CameraInformation.MSG_ID])), 300);
    // rectangle (COMMAND_LONG) → stop → point (COMMAND_INT) → stop, a quarter of the time each.
    const quarter = seconds * 1000 / 4;
    const stop = name => () => { phase = name; send(commandLong(1, 100, C.MavCmd.CAMERA_STOP_TRACKING, [0])); };
    setTimeout(() => {
      const rect = require('fs').readFileSync(rectFile, 'utf8').trim().split(/\s+/).map(Number);
      if (rect.length !== 4 || rect.some(v => !Number.isFinite(v))) throw new Error(`${rectFile}: want X0 Y0 X1 Y1`);
      phase = 'rectangle';
      print({ msg: 'RECTANGLE_SENT', rect });
      send(commandLong(1, 100, C.MavCmd.CAMERA_TRACK_RECTANGLE, [...rect, 0]));
    }, 500);
    setTimeout(stop('stopped_once'), quarter);
    setTimeout(() => {
      // The image centre, where the tracked car was brought before the stop, as COMMAND_INT (x, y: params 5, 6).
      phase = 'point';
      send(commandInt(1, 100, C.MavCmd.CAMERA_TRACK_POINT, [0.5, 0.5, 0.08, 0], 0, 0, 0));
    }, 2 * quarter);
    setTimeout(stop('stopped'), 3 * quarter);
    setTimeout(() => { clearInterval(beats); close(); }, seconds * 1000);
  });
}

const [role, ...a] = process.argv.slice(2);
if (role === 'manager' && a.length === 5) manager(+a[0], +a[1], +a[2], +a[3], +a[4]);
else if (role === 'relay' && a.length === 5) relay(+a[0], +a[1], +a[2], +a[3], +a[4]);
else if (role === 'camera' && a.length === 4) camera(+a[0], +a[1], a[2], +a[3]);
else {
  process.stderr.write('usage: standard_peer.js manager UP DOWN PITCH_DEG YAW_DEG SECONDS | relay UP DOWN GCS_REQUESTS MORE_REQUESTS SECONDS | camera UP DOWN RECT_FILE SECONDS\n');
  process.exit(2);
}
