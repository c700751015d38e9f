#!/usr/bin/env node
// Plays an exported glTF in three.js as a viewer does (GLTFLoader, AnimationMixer, the
// mesh's own morph targets and skeleton) and writes where every vertex of the first mesh
// is, in world space, at the given times of the first animation.
//   three-sample.mjs FILE.glb OUT.bin TIME...
// OUT.bin: float32 [times][vertices][x y z]. Prints a JSON summary: the mesh's class
// (SkinnedMesh or Mesh), vertex, morph target, bone and animation counts, the bone names.
// Exits 2 when the file does not load.
import fs from 'node:fs';
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';

// three's FileLoader (a .gltf's data: URIs, through fetch) reports progress with the
// browser's ProgressEvent, which Node lacks.
globalThis.ProgressEvent ??= class ProgressEvent extends Event {
  constructor(type, init = {}) {
    super(type);
    Object.assign(this, init);
  }
};

const [file, out, ...timeArgs] = process.argv.slice(2);
if (!file || !out || timeArgs.length === 0) {
  console.error('usage: three-sample.mjs FILE.glb OUT.bin TIME...');
  process.exit(2);
}
const times = timeArgs.map(Number);

// Node has no image decoder (GLTFLoader's textures need a DOM): a .gltf's images,
// textures and materials are dropped first; vertex positions do not depend on them.
function withoutImages(bytes) {
  const json = JSON.parse(bytes.toString('utf8'));
  for (const key of ['images', 'textures', 'samplers', 'materials']) delete json[key];
  for (const mesh of json.meshes || []) for (const primitive of mesh.primitives || []) delete primitive.material;
  return Buffer.from(JSON.stringify(json));
}

function load(path) {
  let bytes = fs.readFileSync(path);
  if (path.toLowerCase().endsWith('.gltf')) bytes = withoutImages(bytes);
  const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
  return new Promise((resolve, reject) => new GLTFLoader().parse(buffer, '', resolve, reject));
}

let gltf;
try {
  gltf = await load(file);
} catch (e) {
  console.error(`three-sample: ${file}: ${e && e.message ? e.message : e}`);
  process.exit(2);
}

let mesh = null;
gltf.scene.traverse((o) => { if (!mesh && o.isMesh) mesh = o; });
if (!mesh) {
  console.error(`three-sample: ${file}: no mesh in the scene`);
  process.exit(2);
}
const mixer = new THREE.AnimationMixer(gltf.scene);
if (gltf.animations.length > 0) mixer.clipAction(gltf.animations[0]).play();

const count = mesh.geometry.attributes.position.count;
const positions = new Float32Array(times.length * count * 3);
const p = new THREE.Vector3();
times.forEach((t, i) => {
  mixer.setTime(t);
  gltf.scene.updateMatrixWorld(true);
  for (let v = 0; v < count; ++v) {
    mesh.getVertexPosition(v, p);  // morph targets, then the bones (4 influences)
    p.applyMatrix4(mesh.matrixWorld);
    positions.set([p.x, p.y, p.z], (i * count + v) * 3);
  }
});
fs.writeFileSync(out, Buffer.from(positions.buffer));
console.log(JSON.stringify({
  type: mesh.isSkinnedMesh ? 'SkinnedMesh' : 'Mesh',
  vertices: count,
  morphTargets: (mesh.geometry.morphAttributes.position || []).length,
  bones: mesh.isSkinnedMesh ? mesh.skeleton.bones.length : 0,
  boneNames: mesh.isSkinnedMesh ? mesh.skeleton.bones.map((b) => b.name) : [],
  animations: gltf.animations.length,
  duration: gltf.animations.length > 0 ? gltf.animations[0].duration : 0,
}));
