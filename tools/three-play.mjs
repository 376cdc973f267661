// Plays a clip of a glTF file in three.js (its own GLTFLoader and AnimationMixer, headless
// in Node) and prints the world matrix of each named node at each time, as JSON:
//   node tools/three-play.mjs FILE CLIP NODE,NODE... T,T...
// {"NODE": [[16 numbers, column by column], ...], ...}; three.js names "car 2" car_2.
import { readFile } from "node:fs/promises";
import { GLTFLoader } from "three/examples/jsm/loaders/GLTFLoader.js";
import { AnimationMixer, LoopOnce } from "three";

const [file, clipName, nodes, times] = process.argv.slice(2);
const bytes = await readFile(file);
const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
const gltf = await new Promise((ok, fail) => new GLTFLoader().parse(buffer, "", ok, fail));
const clip = gltf.animations.find((a) => a.name === clipName);
const mixer = new AnimationMixer(gltf.scene);
// once, held at its end: a looping action is back at its start at the clip's duration
const action = mixer.clipAction(clip);
action.setLoop(LoopOnce);
action.clampWhenFinished = true;
action.play();
const out = {};
for (const name of nodes.split(",")) out[name] = [];
for (const t of times.split(",").map(Number)) {
  mixer.setTime(t);
  gltf.scene.updateMatrixWorld(true);
  for (const name of nodes.split(",")) {
    const node = gltf.scene.getObjectByName(name.replace(/ /g, "_"));
    out[name].push(node.matrixWorld.elements.slice());
  }
}
console.log(JSON.stringify(out));
