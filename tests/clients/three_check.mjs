// three.js reads what the exporters wrote, in plain Node: GLTFLoader for a .glb, BVHLoader for a
// .bvh. Prints JSON: the clips (name, duration, track and key counts), the joint names, and the
// world position (metres, Y up) of every joint at every key time, sampled through an
// AnimationMixer as a player would. For a skinned .glb the positions are those of the skin: each
// joint's bind position carried through the skinning matrices three.js builds from the file
// (bone world matrix x inverse bind matrix, with the mesh's bind matrix).
import { readFileSync } from 'node:fs';
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { BVHLoader } from 'three/addons/loaders/BVHLoader.js';

const [path, kind] = [process.argv[2], process.argv[3] ?? (process.argv[2].endsWith('.bvh') ? 'bvh' : 'glb')];

function keyTimes(clip) {
  return Array.from(clip.tracks[0].times);
}

function sample(root, clip, times, positionsOf) {
  const mixer = new THREE.AnimationMixer(root);
  // played once and held at its end, so that the last key time shows the last frame (a
  // repeating clip is back at its start there)
  const action = mixer.clipAction(clip);
  action.setLoop(THREE.LoopOnce, 1);
  action.clampWhenFinished = true;
  action.play();
  const out = {};
  for (const t of times) {
    mixer.setTime(t);
    root.updateMatrixWorld(true);
    for (const [name, p] of positionsOf()) (out[name] ??= []).push([p.x, p.y, p.z]);
  }
  return out;
}

function clipInfo(clip) {
  return { name: clip.name, duration: clip.duration, tracks: clip.tracks.length, keys: clip.tracks[0].times.length };
}

function skinnedJoints(mesh) {
  // joint i's position at bind, in the mesh's space: bindMatrixInverse x inverse(boneInverse_i) x origin
  const sk = mesh.skeleton;
  const bind = sk.boneInverses.map((inv) =>
    new THREE.Vector3().applyMatrix4(new THREE.Matrix4().copy(inv).invert()).applyMatrix4(mesh.bindMatrixInverse));
  return () => sk.bones.map((bone, i) => {
    const m = new THREE.Matrix4().multiplyMatrices(bone.matrixWorld, sk.boneInverses[i]);
    const p = bind[i].clone().applyMatrix4(mesh.bindMatrix).applyMatrix4(m).applyMatrix4(mesh.bindMatrixInverse);
    return [bone.name, p.applyMatrix4(mesh.matrixWorld)];
  });
}

function namedNodes(root, names) {
  return () => names.map((n) => [n, root.getObjectByName(n).getWorldPosition(new THREE.Vector3())]);
}

async function checkGlb() {
  const data = readFileSync(path);
  const buf = data.buffer.slice(data.byteOffset, data.byteOffset + data.byteLength);
  const gltf = await new Promise((ok, fail) => new GLTFLoader().parse(buf, '', ok, fail));
  const scene = gltf.scene;
  let skinned = null;
  const names = [];
  scene.traverse((o) => {
    if (o.isSkinnedMesh) skinned = o;
    if (o.name) names.push(o.name);
  });
  const clip = gltf.animations[0];
  const joints = skinned ? skinned.skeleton.bones.map((b) => b.name) : names.filter((n) => !n.includes('sphere'));
  const sampler = skinned ? skinnedJoints(skinned) : namedNodes(scene, joints);
  return {
    clips: gltf.animations.map(clipInfo), skinned: !!skinned, nodes: names,
    skin_joints: skinned ? joints : [], positions: clip ? sample(scene, clip, keyTimes(clip), sampler) : {},
    times: clip ? keyTimes(clip) : [],
  };
}

function checkBvh() {
  const result = new BVHLoader().parse(readFileSync(path, 'utf8'));
  const bones = result.skeleton.bones;
  const root = bones[0];
  const joints = bones.map((b) => b.name).filter((n) => n !== 'ENDSITE');
  const clip = result.clip;
  const sampler = () => bones.filter((b) => b.name !== 'ENDSITE')
    .map((b) => [b.name, b.getWorldPosition(new THREE.Vector3()).multiplyScalar(0.01)]);
  return { clips: [clipInfo(clip)], joints, positions: sample(root, clip, keyTimes(clip), sampler), times: keyTimes(clip) };
}

const out = kind === 'bvh' ? checkBvh() : await checkGlb();
console.log(JSON.stringify(out));
