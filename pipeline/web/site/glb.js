// Reads the proxy from binary glTF 2.0 (what io/gltf/glb.cpp writes): one triangle
// mesh, float positions and normals, uint32 indices. Throws on anything else.
export function parseGlb(buffer) {
  const view = new DataView(buffer);
  const fail = (what) => { throw new Error(`proxy.glb: ${what}`); };
  if (buffer.byteLength < 28 || view.getUint32(0, true) !== 0x46546C67) fail('not a glb');
  const jsonLength = view.getUint32(12, true);
  if (view.getUint32(16, true) !== 0x4E4F534A || 20 + jsonLength + 8 > buffer.byteLength) fail('bad JSON chunk');
  const gltf = JSON.parse(new TextDecoder().decode(new Uint8Array(buffer, 20, jsonLength)));
  const binAt = 20 + jsonLength + 8;
  if (view.getUint32(binAt - 4, true) !== 0x004E4942) fail('no BIN chunk');
  const binLength = view.getUint32(binAt - 8, true);
  const primitive = gltf.meshes[0].primitives[0];
  const read = (index, Type, components) => {
    const accessor = gltf.accessors[index];
    const bufferView = gltf.bufferViews[accessor.bufferView];
    const offset = (bufferView.byteOffset || 0) + (accessor.byteOffset || 0);
    const length = accessor.count * components;
    if (offset + length * 4 > binLength) fail(`accessor ${index} runs past the buffer`);
    return new Type(buffer.slice(binAt + offset, binAt + offset + length * 4));
  };
  return {
    positions: read(primitive.attributes.POSITION, Float32Array, 3),
    normals: read(primitive.attributes.NORMAL, Float32Array, 3),
    indices: read(primitive.indices, Uint32Array, 1),
  };
}
