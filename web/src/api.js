// The backend's API: JSON for folders, missions and cells; meshes in the binary form the
// server writes (console_data.h: "ITMB", header length, JSON header, float32 positions,
// uint32 indices, float32 per-face attributes).

export async function getJson(url, options) {
  const res = await fetch(url, options);
  let body;
  try { body = await res.json(); } catch { body = { error: `${res.status} ${res.statusText}` }; }
  if (!res.ok) {
    const err = new Error(body.error || `${res.status} ${res.statusText}`);
    err.status = res.status;
    throw err;
  }
  return body;
}

export function postJson(url, body) {
  return getJson(url, { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(body) });
}

/// `kind`: mesh (a PLY or a DEM), scan (a scan's points) or filtered (its filtered-out triangles).
export async function getMesh(file, withCost, kind = 'mesh') {
  const url = `api/${kind}?file=${encodeURIComponent(file)}${withCost ? '&cost=1' : ''}`;
  const res = await fetch(url);
  if (!res.ok) {
    let msg = `${res.status}`;
    try { msg = (await res.json()).error; } catch { /* not JSON */ }
    throw new Error(`${file}: ${msg}`);
  }
  return decodeMesh(await res.arrayBuffer());
}

export function decodeMesh(buffer) {
  const magic = new TextDecoder().decode(new Uint8Array(buffer, 0, 4));
  if (magic !== 'ITMB') throw new Error('not an ITMB mesh');
  const headerLength = new DataView(buffer).getUint32(4, true);
  const header = JSON.parse(new TextDecoder().decode(new Uint8Array(buffer, 8, headerLength)));
  let offset = 8 + headerLength;
  const positions = new Float32Array(buffer, offset, header.vertices * 3);
  offset += positions.byteLength;
  const indices = new Uint32Array(buffer, offset, header.faces * 3);
  offset += indices.byteLength;
  const attributes = {};
  for (const name of header.face_attributes) {
    attributes[name] = new Float32Array(buffer, offset, header.faces);
    offset += header.faces * 4;
  }
  return { origin: header.origin, vertices: header.vertices, faces: header.faces, positions, indices, attributes };
}
