// Decodes DIS PDUs with open-dis (npm, the Open-DIS project): one PDU per line of hex on stdin,
// a JSON array on stdout with what the integration test compares (Bridge.* in bridge_test.cpp).
const dis = require('open-dis/dist/dis7.min.js');
const lines = require('fs').readFileSync(0, 'utf8').split('\n').filter((l) => l.length > 0);
const out = lines.map((hex) => {
  const bytes = Buffer.from(hex, 'hex');
  const ab = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.length);
  const pdu = new dis.EntityStatePdu();
  pdu.initFromBinary(new dis.InputStream(ab));
  const m = pdu.marking;
  const chars = (m.characters || []).map((c) => String.fromCharCode(c)).join('').replace(/\0+$/, '');
  return {
    version: pdu.protocolVersion, exercise: pdu.exerciseID, type: pdu.pduType,
    family: pdu.protocolFamily, length: pdu.length, timestamp: pdu.timestamp,
    site: pdu.entityID.siteID, application: pdu.entityID.applicationID, entity: pdu.entityID.entityID,
    force: pdu.forceId,
    kind: pdu.entityType.entityKind, domain: pdu.entityType.domain, country: pdu.entityType.country,
    category: pdu.entityType.category, subcategory: pdu.entityType.subcategory,
    x: pdu.entityLocation.x, y: pdu.entityLocation.y, z: pdu.entityLocation.z,
    psi: pdu.entityOrientation.psi, theta: pdu.entityOrientation.theta, phi: pdu.entityOrientation.phi,
    vx: pdu.entityLinearVelocity.x, vy: pdu.entityLinearVelocity.y, vz: pdu.entityLinearVelocity.z,
    algorithm: pdu.deadReckoningParameters.deadReckoningAlgorithm,
    wx: pdu.deadReckoningParameters.entityAngularVelocity.x,
    ax: pdu.deadReckoningParameters.entityLinearAcceleration.x,
    marking_set: m.characterSet, marking: chars,
  };
});
process.stdout.write(JSON.stringify(out));
