// The web page as a user sees it, in Debian's Chromium driven by playwright-core: it reaches
// `ready`, draws the curve and the model, loads a path= address and a file given to its file
// input, reports a bad file with its name and line, draws another picture for another
// method, shows the compare views, edits the path in edit mode (drag, axis lock, undo and
// redo, extrude, insert, delete, the save button and Ctrl+S, asking before a reload), draws
// the object at interpolated keys and switches their way with the panel's buttons, tells
// which flips an edit removed and what it changed for each method, and logs no console
// errors. Screenshots go to
// web/test/out/ to be looked at. Run by `npm test --prefix web` after `bash web/build.sh`.
//
// WebGL2 runs on SwiftShader (--disable-gpu); WebGPU would need the GPU process, so the
// page falls back to WebGL2, which is what this test checks.

import { readFile, mkdir, writeFile } from "node:fs/promises";
import { join } from "node:path";
import { fileURLToPath } from "node:url";
import { PNG } from "pngjs";
import { fixtures, launch, serve } from "./serve.mjs";

const here = fileURLToPath(new URL(".", import.meta.url));
const out = join(here, "out");

let failures = 0;
function check(ok, what) {
  console.log(`${ok ? "ok  " : "FAIL"} ${what}`);
  if (!ok) failures += 1;
}

await mkdir(out, { recursive: true });
// a random walk of 100,000 control points (made here, served from out/ as /extra/)
{
  // mulberry32: uniform in [-1, 1)
  let seed = 1;
  const next = () => {
    seed = (seed + 0x6d2b79f5) | 0;
    let t = Math.imul(seed ^ (seed >>> 15), 1 | seed);
    t = (t + Math.imul(t ^ (t >>> 7), 61 | t)) ^ t;
    return (((t ^ (t >>> 14)) >>> 0) / 4294967296) * 2 - 1;
  };
  let [x, y, z] = [0, 0, 0];
  const lines = [];
  for (let i = 0; i < 100000; i++) {
    x += next();
    y += next();
    z += next();
    lines.push(`${x.toFixed(5)} ${y.toFixed(5)} ${z.toFixed(5)}`);
  }
  await writeFile(join(out, "walk100k.txt"), lines.join("\n") + "\n");
}
const { base, server } = await serve(out);
const browser = await launch();

/// Opens `query` in a new 1280x720 page; the page, its console errors and its status once
/// it is `ready` or `error` (or the last one after the timeout).
async function open(query) {
  const page = await browser.newPage({ viewport: { width: 1280, height: 720 } });
  const errors = [];
  page.on("console", (m) => {
    if (m.type() === "error") errors.push(m.text());
  });
  page.on("pageerror", (e) => errors.push(String(e)));
  await page.goto(`${base}/${query}`);
  const status = await waitStatus(page, /^(ready|error)/, 120000);
  return { page, errors, status };
}

async function waitStatus(page, pattern, timeout = 60000) {
  const start = Date.now();
  let text = "";
  while (Date.now() - start < timeout) {
    text = (await page.textContent("#pathfollow-status", { timeout: timeout })) ?? "";
    if (pattern.test(text)) return text;
    await page.waitForTimeout(100);
  }
  return text;
}

/// A screenshot, saved as `name`.png and decoded.
async function picture(page, name) {
  // two frames after the status: the views are drawn
  await page.waitForTimeout(1500);
  const png = await page.screenshot();
  await writeFile(join(out, `${name}.png`), png);
  return PNG.sync.read(png);
}

/// Pixels `[r, g, b]` of `img` for which `test` holds, in the rectangle `[x0, x1) × [y0, y1)`.
function countWhere(img, test, [x0, y0, x1, y1] = [0, 0, img.width, img.height]) {
  let n = 0;
  for (let y = y0; y < y1; y++) {
    for (let x = x0; x < x1; x++) {
      const i = (y * img.width + x) * 4;
      if (test([img.data[i], img.data[i + 1], img.data[i + 2]])) n += 1;
    }
  }
  return n;
}

/// Pixels of `img` within `tolerance` of `rgb`, in the rectangle `[x0, x1) × [y0, y1)`.
function count(img, rgb, tolerance, rect) {
  return countWhere(img, (p) => rgb.every((c, k) => Math.abs(p[k] - c) <= tolerance), rect);
}

// colours as the renderer draws them: the curve (colors::CURVE) and the model (colors::MODEL)
// on the scene's background, the method colours of the labels
const CURVE = [26, 82, 199];
const METHODS = {
  "axis-angle": [229, 76, 63],
  frenet: [242, 178, 25],
  rmf: [63, 178, 89],
  "world-up": [76, 127, 242],
  banked: [178, 89, 216],
};

try {
  // 1. the built-in scene: ready, the curve drawn
  const first = await open("?u=4.5");
  check(first.status === "ready: 12 control points, 9 segments, rmf", `ready (${first.status})`);
  const rmf = await picture(first.page, "spiral-rmf");
  const views = [0, 0, 900, 720]; // the panel is on the right
  const curvePixels = count(rmf, CURVE, 30, views);
  check(curvePixels > 300, `the curve is drawn in its colour (${curvePixels} pixels)`);
  // the model: pixels neither background, nor curve blue, nor grey, near the middle of the views
  const warm = countWhere(rmf, ([r, g, b]) => r > g + 40 && r > b + 40, [100, 100, 800, 620]);
  check(warm > 30, `the model and its red frame axis show (${warm} warm pixels)`);

  // downloads: the panel's buttons (where the panel puts them at this size) give a .glb
  // and the samples as CSV, computed in the page
  for (const [label, x, name, checkFile] of [
    ["download .glb", 997, "pathfollow.glb", (b) => b.subarray(0, 4).toString() === "glTF" && b.length > 10000],
    ["download samples .csv", 1128, "pathfollow-rmf.csv", (b) => {
      const lines = b.toString().trim().split("\n");
      return lines[0] === "segment,t,u,s,x,y,z,dx,dy,dz,ddx,ddy,ddz,qx,qy,qz,qw" && lines.length === 92;
    }],
  ]) {
    const wait = first.page.waitForEvent("download", { timeout: 20000 }).catch(() => null);
    await first.page.mouse.click(x, 586);
    const d = await wait;
    let ok = false;
    let got = "no download";
    if (d) {
      const file = join(out, d.suggestedFilename());
      await d.saveAs(file);
      const bytes = await readFile(file);
      got = `${d.suggestedFilename()}, ${bytes.length} bytes`;
      ok = d.suggestedFilename() === name && checkFile(bytes);
    }
    check(ok, `${label} (${got})`);
  }
  // the page's samples are the command line's, byte for byte (where a build is there)
  const cli = join(here, "..", "..", "target", "debug", "pathfollow");
  try {
    const { execFileSync } = await import("node:child_process");
    const expected = execFileSync(cli, ["sample"]);
    const got = await readFile(join(out, "pathfollow-rmf.csv"));
    check(Buffer.compare(expected, got) === 0, "the CSV equals `pathfollow sample`'s");
  } catch (e) {
    console.log(`SKIPPED: no ${cli} to compare the CSV with (${e.code ?? e})`);
  }

  // one set of controls, the panel's: its "open control points…" opens the page's own file
  // input (a real click, the browser's file chooser), its "save (Ctrl+S)" downloads the
  // points through the page's save path; the input and button are out of sight
  const chooser = first.page.waitForEvent("filechooser", { timeout: 20000 }).catch(() => null);
  await first.page.mouse.click(1017, 504);
  const chosen = await chooser;
  check(chosen !== null, "the panel's open button opens the file chooser");
  if (chosen) {
    await chosen.setFiles(join(fixtures, "s-curve.txt"));
    const loaded = await waitStatus(first.page, /^ready: 6 control points/);
    check(loaded.startsWith("ready: 6 control points"), `a file chosen through the panel loads (${loaded})`);
    const wait = first.page.waitForEvent("download", { timeout: 20000 }).catch(() => null);
    await first.page.mouse.click(1005, 641);
    const d = await wait;
    let text = "no download";
    if (d) {
      const file = join(out, "panel-save.txt");
      await d.saveAs(file);
      text = (await readFile(file)).toString();
    }
    const numbers = (t) => t.split("\n").filter((l) => l.trim() && !l.startsWith("#")).map((l) => l.trim().split(/\s+/).map(Number));
    const expected = numbers((await readFile(join(fixtures, "s-curve.txt"))).toString());
    check(d?.suggestedFilename() === "s-curve.txt" && JSON.stringify(numbers(text)) === JSON.stringify(expected),
      `the panel's save downloads the points (${d?.suggestedFilename()}: ${text.split("\n").length} lines)`);
  }
  const quiet = await first.page.evaluate(() => ["pathfollow-open", "pathfollow-save"].map((id) => {
    const r = document.getElementById(id).getBoundingClientRect();
    return r.width * r.height;
  }));
  check(quiet.every((a) => a <= 1), `the page's input and button are out of sight (${quiet})`);

  // 2. another method: another picture at the same u
  const frenet = await open("?u=4.5&method=frenet");
  check(frenet.status === "ready: 12 control points, 9 segments, frenet", `method=frenet (${frenet.status})`);
  const fpic = await picture(frenet.page, "spiral-frenet");
  let differing = 0;
  for (let i = 0; i < Math.min(fpic.data.length, rmf.data.length); i += 4) {
    const x = (i / 4) % rmf.width;
    if (x < 900 && Math.abs(fpic.data[i] - rmf.data[i]) + Math.abs(fpic.data[i + 1] - rmf.data[i + 1]) > 40) differing += 1;
  }
  check(differing > 100, `frenet draws another picture than rmf (${differing} pixels differ)`);
  await frenet.page.close(); // a page left open keeps drawing, and SwiftShader shares the CPU

  // antialiasing off: one sample a pixel, drawn into the view's texture itself
  const aliased = await open("?u=4.5&aa=0");
  check(aliased.status.startsWith("ready"), `aa=0 (${aliased.status})`);
  const apic = await picture(aliased.page, "spiral-aa0");
  const aliasedCurve = count(apic, CURVE, 30, views);
  check(aliasedCurve > 300, `without antialiasing the curve is drawn (${aliasedCurve} pixels)`);
  await aliased.page.close();

  // the ribbon: ribbon=1 draws rmf's band, light and dark green, which rmf's picture lacks
  const ribboned = await open("?u=4.5&ribbon=1");
  check(ribboned.status.startsWith("ready"), `ribbon=1 (${ribboned.status})`);
  const rpic = await picture(ribboned.page, "spiral-ribbon");
  const green = (img) => countWhere(img, ([r, g, b]) => g > r + 35 && g > b + 15, views);
  const [withRibbon, without] = [green(rpic), green(rmf)];
  check(withRibbon > 4000 && withRibbon > 5 * Math.max(without, 1),
    `ribbon=1 draws the band (${withRibbon} green pixels, ${without} without)`);
  await ribboned.page.close();

  // 3. a path= address, closed, fetched from the same site
  const loop = await open("?path=fixtures/loop.txt&closed=1&model=fixtures/dart.obj");
  check(loop.status === "ready: 6 control points, 6 segments, rmf", `path= and model= load (${loop.status})`);
  await picture(loop.page, "loop");
  await loop.page.close();
  // a glTF binary model by address, as the OBJ
  const glb = await open("?path=fixtures/loop.txt&closed=1&model=fixtures/dart.glb");
  check(glb.status === "ready: 6 control points, 6 segments, rmf", `model= takes a .glb (${glb.status})`);
  await picture(glb.page, "loop-glb");
  await glb.page.close();
  // a .gltf and an OBJ by address fetch the .bin and the .mtl they name from beside them,
  // and are drawn in their materials' colours (paused at one place: what shows of the red
  // half should not depend on how far playback got)
  for (const model of ["blender-separate.gltf", "blender.obj"]) {
    const named = await open(`?path=fixtures/loop.txt&closed=1&model=writers/${model}&u=0.5`);
    check(named.status === "ready: 6 control points, 6 segments, rmf", `model=${model} (${named.status})`);
    const npic = await picture(named.page, `loop-${model}`);
    const red = countWhere(npic, ([r, g, b]) => r > 90 && 3 * g < r && 3 * b < r, views);
    check(red > 60, `model=${model} is drawn in its materials' colours (${red} red pixels)`);
    await named.page.close();
  }

  // 4. a file given to the page's file input, then a bad one: the last good scene stays
  const { page } = first;
  await page.focus("#pathfollow-file");
  await page.setInputFiles("#pathfollow-file", join(fixtures, "loop.txt"));
  const given = await waitStatus(page, /^ready: 6 control points/);
  check(given === "ready: 6 control points, 3 segments, rmf", `a file from the file input loads (${given})`);
  // the keyboard is the viewer's again once the file is chosen: Tab turns edit mode on, and off
  const editOn = async () => page.evaluate(() => document.getElementById("pathfollow-status").dataset.edit);
  for (const want of ["1", "0"]) {
    await page.keyboard.press("Tab");
    const start = Date.now();
    while ((await editOn()) !== want && Date.now() - start < 10000) await page.waitForTimeout(100);
    check((await editOn()) === want, `Tab after choosing a file turns edit mode ${want === "1" ? "on" : "off"}`);
  }
  // a .gltf given alone names the .bin it needs; given with it, it loads in its colours
  // (Blender's red back half and blue front half)
  const writers = join(here, "../../crates/pathfollow-io/tests/data/writers");
  await page.setInputFiles("#pathfollow-file", join(writers, "blender-separate.gltf"));
  const alone = await waitStatus(page, /^error/);
  check(alone.includes("blender-separate.gltf") && alone.includes("needs blender-separate.bin"),
    `a .gltf without its .bin names it (${alone})`);
  await page.setInputFiles("#pathfollow-file",
    ["blender-separate.gltf", "blender-separate.bin"].map((f) => join(writers, f)));
  const both = await waitStatus(page, /^ready/);
  check(both.startsWith("ready: 6 control points"), `a .gltf with its .bin loads (${both})`);
  const coloured = await picture(page, "gltf-with-bin");
  const red = countWhere(coloured, ([r, g, b]) => r > 90 && 3 * g < r && 3 * b < r, views);
  check(red > 60, `the model is drawn in its materials' colours (${red} red pixels)`);
  await page.setInputFiles("#pathfollow-file", join(fixtures, "bad.txt"));
  const bad = await waitStatus(page, /^error/);
  check(bad === 'error: bad.txt:2: expected 3 numbers, found 2: "1 2"', `a bad file says its name and line (${bad})`);
  await picture(page, "after-bad-file");
  await page.close();

  // 5. compare mode: five views, each labelled in its colour
  const compare = await open("?compare=1&u=4.5");
  check(compare.status === "ready: 12 control points, 9 segments, compare", `compare=1 (${compare.status})`);
  const cpic = await picture(compare.page, "compare");
  for (const [name, rgb] of Object.entries(METHODS)) {
    const n = count(cpic, rgb, 14, [0, 0, 900, 720]);
    check(n > 15, `the ${name} view is labelled in its colour (${n} pixels)`);
  }
  await compare.page.close();

  // 6. edit mode with the real mouse and keys, checked in the status attributes and the
  // bytes of the downloads
  const edit = await open("?path=fixtures/loop.txt&edit=1&u=0.5");
  const ep = edit.page;
  check(edit.status === "ready: 6 control points, 3 segments, rmf", `edit=1 (${edit.status})`);
  const attrs = async () => ep.evaluate(() => {
    const e = document.getElementById("pathfollow-status");
    return {
      points: JSON.parse(e.dataset.points ?? "[]"),
      selected: JSON.parse(e.dataset.selected ?? "[]"),
      edits: Number(e.dataset.edits),
      dirty: e.dataset.dirty,
      edit: e.dataset.edit,
      status: e.textContent,
    };
  });
  const until = async (what, test) => {
    const start = Date.now();
    let a = await attrs();
    while (!test(a) && Date.now() - start < 20000) {
      await ep.waitForTimeout(100);
      a = await attrs();
    }
    check(test(a), `${what} (${JSON.stringify({ ...a, points: a.points.length })})`);
    return a;
  };
  const drag = async ([x, y], [dx, dy], during = () => {}) => {
    await ep.mouse.move(x, y);
    await ep.mouse.down();
    for (let k = 1; k <= 10; k++) {
      await during(k);
      await ep.mouse.move(x + (dx * k) / 10, y + (dy * k) / 10);
      await ep.waitForTimeout(60);
    }
    await ep.mouse.up();
  };
  const saved = async (how) => {
    const wait = ep.waitForEvent("download", { timeout: 20000 }).catch(() => null);
    await how();
    const d = await wait;
    if (!d) return { name: "no download", lines: [] };
    const file = join(out, `edit-${Date.now()}-${d.suggestedFilename()}`);
    await d.saveAs(file);
    const text = (await readFile(file)).toString();
    return { name: d.suggestedFilename(), text, lines: text.trim().split("\n").map((l) => l.split(" ")) };
  };
  let a = await until("the handles are there, edit mode on", (a) => a.points.length === 6 && a.edit === "1");
  await ep.waitForTimeout(1500);
  a = await attrs();
  const original = (await readFile(join(fixtures, "loop.txt"))).toString().split("\n")
    .filter((l) => l && !l.startsWith("#")).map((l) => l.trim().split(/\s+/).map(Number));

  // a drag of point 2 is one step; undo and redo
  await drag(a.points[2], [40, 30]);
  await until("a drag is one step, unsaved", (a) => a.edits === 1 && a.dirty === "1");
  await ep.keyboard.press("Control+z");
  await until("Ctrl+Z undoes it", (a) => a.edits === 0);
  await ep.keyboard.press("Control+Shift+z");
  await until("Ctrl+Shift+Z redoes it", (a) => a.edits === 1);
  const save1 = await saved(() => ep.evaluate(() => document.getElementById("pathfollow-save").click()));
  check(save1.name === "loop.txt", `the save button downloads loop.txt (${save1.name})`);
  const moved = save1.lines.map((l) => l.map(Number));
  check(moved.length === 6 && [0, 1, 3, 4, 5].every((i) => moved[i].every((v, k) => v === original[i][k]))
    && moved[2].some((v, k) => v !== original[2][k]), `only point 2 moved (${save1.text?.split("\n")[2]})`);
  await until("saved: not dirty", (a) => a.dirty === "0");

  // the keyboard stays with the viewer after the page's own button: Ctrl+Z, save again,
  // and the file is the original; Ctrl+Shift+Z, Delete and save: the dragged points
  // without the one selected
  const numbers = (lines) => JSON.stringify(lines.map((l) => l.map(Number)));
  await ep.keyboard.press("Control+z");
  await until("Ctrl+Z after the save button undoes the drag", (a) => a.edits === 0);
  const undone = await saved(() => ep.evaluate(() => document.getElementById("pathfollow-save").click()));
  check(numbers(undone.lines) === JSON.stringify(original), `the save after Ctrl+Z is the original (${undone.text})`);
  await ep.keyboard.press("Control+Shift+z");
  a = await until("Ctrl+Shift+Z after the save button redoes it", (a) => a.edits === 1);
  const gone = a.selected;
  await ep.keyboard.press("Delete");
  await until("Delete deletes the selected point", (a) => a.points.length === 5 && a.edits === 2);
  const deleted = await saved(() => ep.evaluate(() => document.getElementById("pathfollow-save").click()));
  check(gone.length === 1 && numbers(deleted.lines) === JSON.stringify(moved.filter((_, i) => i !== gone[0])),
    `the save after Delete is the dragged points without point ${gone} (${deleted.text})`);
  // a key pressed while the button has the focus goes to the viewer too
  await ep.focus("#pathfollow-save");
  await ep.keyboard.press("Control+z");
  await until("Ctrl+Z with the focus on the button brings the point back", (a) => a.points.length === 6 && a.edits === 1);
  await saved(() => ep.evaluate(() => document.getElementById("pathfollow-save").click()));
  await until("saved again: not dirty", (a) => a.dirty === "0");

  // X pressed while dragging point 4 locks the move to the world's X; Ctrl+S downloads
  a = await attrs();
  await drag(a.points[4], [-50, 25], async (k) => { if (k === 3) await ep.keyboard.press("x"); });
  await until("the locked move", (a) => a.edits === 2);
  const save2 = await saved(() => ep.keyboard.press("Control+s"));
  check(save2.lines.length === 6 && save2.lines[4][0] !== save1.lines[4][0]
    && save2.lines[4][1] === save1.lines[4][1] && save2.lines[4][2] === save1.lines[4][2],
    `Ctrl+S saves; X locked the move to x (${save1.lines[4]?.join(" ")} -> ${save2.lines[4]?.join(" ")})`);

  // select the last point, E extrudes a new one beyond it, moved and placed with a click
  a = await attrs();
  await ep.mouse.click(...a.points[5]);
  await until("a click selects", (a) => JSON.stringify(a.selected) === "[5]");
  await ep.keyboard.press("e");
  await ep.mouse.move(a.points[5][0] + 30, a.points[5][1] + 10);
  await ep.waitForTimeout(300);
  await ep.mouse.move(a.points[5][0] + 50, a.points[5][1] + 20);
  await ep.waitForTimeout(300);
  await ep.mouse.click(a.points[5][0] + 50, a.points[5][1] + 20);
  a = await until("E extrudes a seventh point", (a) => a.points.length === 7 && a.status.startsWith("ready: 7 control points, 4 segments"));

  // holding I shows where the point would go; letting go inserts it
  const [p0, p1, p2] = [a.points[0], a.points[1], a.points[2]];
  await ep.mouse.move((p0[0] + 4 * p1[0] + p2[0]) / 6, (p0[1] + 4 * p1[1] + p2[1]) / 6);
  await ep.keyboard.down("i");
  await ep.waitForTimeout(700);
  await picture(ep, "edit-insert-preview");
  await ep.keyboard.up("i");
  a = await until("I inserts an eighth point", (a) => a.points.length === 8);

  // X deletes the selected point (the one inserted is selected); undo brings it back
  await ep.keyboard.press("x");
  a = await until("X deletes the selection", (a) => a.points.length === 7);
  await ep.keyboard.press("Control+z");
  a = await until("undo brings it back", (a) => a.points.length === 8 && a.edits === 4);
  await ep.mouse.click(...a.points[3]);
  await until("select point 3", (a) => JSON.stringify(a.selected) === "[3]");
  await picture(ep, "edit-selected");
  check(a.dirty === "1", "unsaved edits are marked");
  const title = await ep.title();
  check(title.includes("unsaved"), `the title marks them (${title})`);

  // reloading the page with unsaved edits asks first; dismissed, the edits stay
  let asked = false;
  ep.on("dialog", async (d) => { asked = d.type() === "beforeunload"; await d.dismiss(); });
  await ep.reload({ timeout: 5000 }).catch(() => {});
  await ep.waitForTimeout(1000);
  check(asked, "reloading with unsaved edits asks first");
  a = await attrs();
  check(a.points.length === 8 && a.dirty === "1", `dismissed, the edits stay (${a.points.length} points)`);
  await ep.close();

  // 6b. points on the curve (through=1): the handles are the file's points, on the curve; a
  // real drag of one, saved through the page's save button, moves that point alone, under a
  // line that says to read the file with --through, and the curve of the saved file passes
  // through every saved point (`pathfollow sample --through`)
  {
    const th = await open("?path=fixtures/loop.txt&through=1&edit=1&u=0.5");
    const tp = th.page;
    check(th.status === "ready: 6 through points (8 control points), 5 segments, rmf", `through=1 (${th.status})`);
    const tattrs = async () => tp.evaluate(() => {
      const e = document.getElementById("pathfollow-status");
      return { points: JSON.parse(e.dataset.points ?? "[]"), edits: Number(e.dataset.edits), dirty: e.dataset.dirty };
    });
    const tuntil = async (what, test) => {
      const start = Date.now();
      let a = await tattrs();
      while (!test(a) && Date.now() - start < 20000) {
        await tp.waitForTimeout(100);
        a = await tattrs();
      }
      check(test(a), `${what} (${JSON.stringify({ ...a, points: a.points.length })})`);
      return a;
    };
    let t = await tuntil("six handles for six through points", (a) => a.points.length === 6);
    await tp.waitForTimeout(1500);
    t = await tattrs();
    const [x, y] = t.points[2];
    await tp.mouse.move(x, y);
    await tp.mouse.down();
    for (let k = 1; k <= 10; k++) {
      await tp.mouse.move(x + 3 * k, y - 4 * k);
      await tp.waitForTimeout(60);
    }
    await tp.mouse.up();
    await tuntil("the drag of a point on the curve is one step", (a) => a.edits === 1 && a.dirty === "1");
    const wait = tp.waitForEvent("download", { timeout: 20000 }).catch(() => null);
    await tp.evaluate(() => document.getElementById("pathfollow-save").click());
    const d = await wait;
    check(d !== null, "the save button downloads the through points");
    if (d) {
      const file = join(out, "loop-through-edited.txt");
      await d.saveAs(file);
      const text = (await readFile(file)).toString();
      const lines = text.trim().split("\n");
      const original = (await readFile(join(fixtures, "loop.txt"))).toString().split("\n")
        .filter((l) => l && !l.startsWith("#")).map((l) => l.trim().split(/\s+/).map(Number));
      const rows = lines.slice(1).map((l) => l.split(" ").map(Number));
      check(lines[0] === "# points the curve passes through at u = 0, 1, 2, ...: read them with --through",
        `the saved file says how to read it (${lines[0]})`);
      check(rows.length === 6 && [0, 1, 3, 4, 5].every((i) => rows[i].every((v, k) => v === original[i][k]))
        && rows[2].some((v, k) => v !== original[2][k]), `only through point 2 moved (${lines[3]})`);
      const cli = join(here, "..", "..", "target", "debug", "pathfollow");
      try {
        const { execFileSync } = await import("node:child_process");
        const csv = execFileSync(cli, ["sample", "--through", "--path", file, "--at", "0,1,2,3,4,5"]).toString().trim().split("\n");
        const header = csv[0].split(",");
        const [cx, cy, cz] = ["x", "y", "z"].map((n) => header.indexOf(n));
        const worst = Math.max(...csv.slice(1).map((r, i) => {
          const v = r.split(",").map(Number);
          return Math.max(...[cx, cy, cz].map((c, k) => Math.abs(v[c] - rows[i][k])));
        }));
        check(worst < 1e-11, `the saved file's curve passes through every saved point (${worst})`);
      } catch (e) {
        console.log(`SKIPPED: no ${cli} to sample the downloaded file with (${e.code ?? e})`);
      }
    }
    check(th.errors.length === 0, `no console errors (${th.errors.join("; ")})`);
    await tp.close();
  }

  // 7. interpolated keys: keys=2&way=euler on a path straight up at u 2, where the Euler
  // angles pass gimbal lock; the panel's slerp button (the real mouse) brings the object
  // back to the exact frame; the state in data-keys
  const keyed = await open("?path=fixtures/vertical.txt&u=2.2&keys=2&way=euler");
  const kp = keyed.page;
  check(keyed.status === "ready: 7 control points, 4 segments, rmf", `keys=2&way=euler (${keyed.status})`);
  const keysNow = async () => JSON.parse(await kp.getAttribute("#pathfollow-status", "data-keys"));
  const keysWhen = async (what, ready) => {
    const start = Date.now();
    let k = await keysNow();
    while (!(k && ready(k)) && Date.now() - start < 20000) {
      await kp.waitForTimeout(100);
      k = await keysNow();
    }
    check(k && ready(k), `${what} (${JSON.stringify(k)})`);
    return k;
  };
  await keysWhen("Euler keys through gimbal lock are far from the exact frame",
    (k) => k.way === "euler" && k.per_segment === 2 && k.error_deg > 45);
  await picture(kp, "keys-euler");
  const canvas = await kp.locator("canvas").boundingBox();
  await kp.mouse.click(canvas.x + 1079, canvas.y + 413);
  await keysWhen("the slerp button: slerp keys are close to it", (k) => k.way === "slerp" && k.error_deg < 2);
  await picture(kp, "keys-slerp");
  await kp.close();

  // 8. what an edit does to each method: a planar S whose inflection flips frenet; a real
  // drag of its last point, turned the way the polygon turns, removes the inflection:
  // data-flips loses frenet's flip, data-influence says what changed, and `pathfollow
  // compare` of the file the save button downloads finds no flip either
  const s = await open("?path=fixtures/s-curve.txt&edit=1");
  const sp = s.page;
  check(s.status === "ready: 6 control points, 3 segments, rmf", `the S curve (${s.status})`);
  const sAttrs = async () => ({
    points: JSON.parse(await sp.getAttribute("#pathfollow-status", "data-points")),
    flips: JSON.parse(await sp.getAttribute("#pathfollow-status", "data-flips")),
    influence: JSON.parse(await sp.getAttribute("#pathfollow-status", "data-influence")),
  });
  const sUntil = async (what, test) => {
    const start = Date.now();
    let a = await sAttrs();
    while (!test(a) && Date.now() - start < 20000) {
      await sp.waitForTimeout(100);
      a = await sAttrs();
    }
    check(test(a), `${what} (flips ${JSON.stringify(a.flips)}, influence ${JSON.stringify(a.influence)})`);
    return a;
  };
  let sa = await sUntil("frenet flips at the S's inflection",
    (a) => a.points.length === 6 && a.flips.some((f) => f.method === "frenet") && a.influence === null);
  await sp.waitForTimeout(1500);
  sa = await sAttrs();
  // the page's flips are compare's: the same methods at the same u (found exactly)
  {
    const cli = join(here, "..", "..", "target", "debug", "pathfollow");
    try {
      const { execFileSync } = await import("node:child_process");
      const report = JSON.parse(execFileSync(cli, ["compare", "--path", join(fixtures, "s-curve.txt"),
        "--format", "json"]).toString());
      const reported = report.methods.flatMap((m) => m.flips.map((f) => [m.method, f.at.u]));
      const shown = sa.flips.map((f) => [f.method, f.u]);
      const same = reported.length === shown.length &&
        reported.every(([m, u], i) => shown[i][0] === m && Math.abs(shown[i][1] - u) < 1e-9);
      check(same, `data-flips are compare's (${JSON.stringify(shown)} / ${JSON.stringify(reported)})`);
    } catch (e) {
      console.log(`SKIPPED: no ${cli} to compare the page's flips with (${e.code ?? e})`);
    }
  }
  // the new last point: past point 4, turned from 3 -> 4 as the polygon turns at 2 and 3
  const [q2, q3, q4, q5] = [2, 3, 4, 5].map((i) => sa.points[i]);
  const cross = (a, b, c) => (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0]);
  const turn = Math.sign(cross(q2, q3, q4));
  const [tx, ty] = [q4[0] - q3[0], q4[1] - q3[1]];
  const angle = turn * 0.5;
  const target = [q4[0] + tx * Math.cos(angle) - ty * Math.sin(angle),
    q4[1] + tx * Math.sin(angle) + ty * Math.cos(angle)];
  await sp.mouse.move(...q5);
  await sp.mouse.down();
  for (let k = 1; k <= 12; k++) {
    await sp.mouse.move(q5[0] + ((target[0] - q5[0]) * k) / 12, q5[1] + ((target[1] - q5[1]) * k) / 12);
    await sp.waitForTimeout(60);
  }
  await sp.mouse.up();
  sa = await sUntil("the drag removes frenet's flip and says what it changed",
    (a) => !a.flips.some((f) => f.method === "frenet") && a.influence !== null && a.influence.frenet.from !== null);
  await picture(sp, "edit-flip-gone");
  const wait = sp.waitForEvent("download", { timeout: 20000 }).catch(() => null);
  await sp.evaluate(() => document.getElementById("pathfollow-save").click());
  const d = await wait;
  check(d !== null, "the save button downloads the S");
  if (d) {
    const file = join(out, `s-curve-edited.txt`);
    await d.saveAs(file);
    const cli = join(here, "..", "..", "target", "debug", "pathfollow");
    try {
      const { execFileSync } = await import("node:child_process");
      const report = JSON.parse(execFileSync(cli, ["compare", "--path", file, "--format", "json"]).toString());
      const frenetFlips = report.methods.find((m) => m.method === "frenet").flips.length;
      check(frenetFlips === 0, `compare of the downloaded file finds no frenet flip (${frenetFlips})`);
      // and `compare --against` the file before says what the panel says
      const against = JSON.parse(execFileSync(cli, ["compare", "--path", file, "--against",
        join(fixtures, "s-curve.txt"), "--format", "json"]).toString());
      const agree = against.methods.every((m) => {
        const v = sa.influence[m.method];
        const [from, to] = m.changed ?? [null, null];
        return v && v.from === from && v.to === to && v.tail_roll_deg === m.tail_roll_deg;
      });
      const gone = against.methods.find((m) => m.method === "frenet").flips_gone;
      check(agree && gone.length === 1, `compare --against agrees with the panel (${JSON.stringify(against.methods.map((m) => m.changed))})`);
    } catch (e) {
      console.log(`SKIPPED: no ${cli} to compare the downloaded file with (${e.code ?? e})`);
    }
  }
  await sp.close();

  // 8b. the page's own elements (the status, the file input and save button the panel
  // uses) lie outside the canvas, at the usual sizes: nothing of the views is covered
  for (const [width, height] of [[1280, 720], [800, 600]]) {
    const sized = await browser.newPage({ viewport: { width, height } });
    await sized.goto(`${base}/?compare=1&curve=danger&u=4.5`);
    await waitStatus(sized, /^ready/, 120000);
    const boxes = await sized.evaluate(() =>
      ["pathfollow-canvas", "pathfollow-status", "pathfollow-open", "pathfollow-save"].map((id) => {
        const r = document.getElementById(id).getBoundingClientRect();
        return { id, left: r.left, top: r.top, right: r.right, bottom: r.bottom };
      }));
    const [canvas, ...own] = boxes;
    const overlaps = own.filter((b) => b.left < canvas.right && b.right > canvas.left
      && b.top < canvas.bottom && b.bottom > canvas.top);
    check(overlaps.length === 0 && own.every((b) => b.bottom <= height),
      `${width}x${height}: the page's own line is beside the canvas, not over it (${JSON.stringify(overlaps.map((b) => b.id))})`);
    const spic = await picture(sized, `page-${width}x${height}`);
    // the views fill their cells: the cells found by their grey borders, the path by its
    // coloured and dark pixels; each spans 70% of its cell or more, clear of
    // the method's label (the top 24 points) and the colour bar (the bottom 40)
    const at = (x, y) => { const i = (y * spic.width + x) * 4; return [spic.data[i], spic.data[i + 1], spic.data[i + 2]]; };
    const border = ([r, g, b]) => Math.abs(r - 170) <= 4 && Math.abs(g - 170) <= 4 && Math.abs(b - 170) <= 4;
    const canvasBox = boxes[0];
    const columns = [0];
    for (let x = 1; x < width - 400; x++) if ([60, 120, 180].every((y) => border(at(x, y)))) columns.push(x);
    const rowsAt = [0];
    for (let y = 1; y < canvasBox.bottom; y++) if ([20, 40, 60].every((x) => border(at(x, y)))) rowsAt.push(y);
    const cells = [];
    // the grid is even: the first border gives the cell's size
    const [cw, ch] = [columns[1] ?? 0, rowsAt[1] ?? 0];
    for (let r = 0; r < 2; r++) for (let c = 0; c < 3; c++) if (r * 3 + c < 5) cells.push([c * cw, r * ch, (c + 1) * cw, (r + 1) * ch]);
    // the drawing's own pixels: coloured (the curve, its tangents, the model, the axes) or
    // darker than the grid (the control polygon), not the light grid or the background
    const pathColour = ([r, g, b]) => Math.max(r, g, b) - Math.min(r, g, b) >= 50 || Math.max(r, g, b) < 175;
    const spans = [];
    for (const [x0, y0, x1, y1] of cells) {
      if (!(x1 > x0 + 50 && y1 > y0 + 50)) { spans.push(null); continue; }
      let [lx, hx, ly, hy] = [Infinity, -1, Infinity, -1];
      for (let y = y0 + 2; y < y1 - 2; y++) for (let x = x0 + 2; x < x1 - 2; x++) {
        if (y > y1 - 42 && x < x0 + 300) continue; // the colour bar
        if (y < y0 + 26 && x < x0 + 130) continue; // the method's name
        if (pathColour(at(x, y))) { lx = Math.min(lx, x); hx = Math.max(hx, x); ly = Math.min(ly, y); hy = Math.max(hy, y); }
      }
      spans.push({ fill: Math.max((hx - lx + 1) / (x1 - x0), (hy - ly + 1) / (y1 - y0)), top: ly - y0, bottom: y1 - hy });
    }
    check(cells.length === 5 && spans.every((s) => s && s.fill >= 0.7 && s.top >= 24 && s.bottom >= 40),
      `${width}x${height}: each view's path fills 70% of its cell, clear of its label and bar (${JSON.stringify(spans.map((s) => s && [s.fill.toFixed(2), s.top, s.bottom]))})`);
    await sized.close();
  }

  // 9. failures in plain words: an address on another site, a missing path, a missing
  // model: one line starting `error:`, no debug form or stack on the page; bad parameters
  // are notes, and the page goes on with the defaults
  const plain = [
    ["?path=https://example.com/x.txt", "error: path=https://example.com/x.txt: only files of this site can be opened by address; choose the file or drop it on the page"],
    ["?path=fixtures/missing.txt", "error: cannot fetch fixtures/missing.txt: HTTP 404: not on this site"],
    ["?model=fixtures/missing.obj", "error: cannot fetch fixtures/missing.obj: HTTP 404: not on this site"],
  ];
  for (const [query, said] of plain) {
    const failed = await open(query);
    const text = await failed.page.evaluate(() => document.body.innerText);
    check(failed.status === said, `${query} says so in one line (${failed.status})`);
    check(!/JsValue|wasm|\bat [^ ]+:\d+/.test(text), `${query}: no debug form or stack on the page`);
    const box = await failed.page.evaluate(() => {
      const r = document.getElementById("pathfollow-status").getBoundingClientRect();
      return { height: r.height };
    });
    check(box.height < 20, `${query}: the status is one line (${JSON.stringify(box)})`);
    await picture(failed.page, `error-${query.replace(/[^a-z]+/g, "-")}`);
    await failed.page.close();
  }
  const noted = await open("?method=nope&u=abc&curve=red&keys=99&way=fast");
  const notes = JSON.parse(await noted.page.evaluate(() => document.getElementById("pathfollow-status").dataset.notes ?? "[]"));
  check(noted.status === "ready: 12 control points, 9 segments, rmf", `bad parameters: the defaults (${noted.status})`);
  for (const [param, what] of [["method=nope", "not a method (axis-angle, frenet, rmf, world-up, banked); showing rmf"],
    ["u=abc", "not a number"], ["curve=red", "not a curve colour (none, ab, twist, step, danger)"],
    ["keys=99", "from 1 to 16"], ["way=fast", "not a way (euler, nlerp, slerp, squad)"]]) {
    check(notes.some((n) => n.startsWith(`${param}: `) && n.includes(what)), `data-notes names ${param} (${JSON.stringify(notes)})`);
  }
  await picture(noted.page, "bad-parameters");
  await noted.page.close();

  // a long path: drawn at once while its analysis is made in a worker, then the plots'
  // status; every control point projected for programs (data-points)
  const walk = await open("?path=extra/walk100k.txt&u=0.5");
  check(walk.status.startsWith("ready: 100000 control points, 99997 segments, rmf"), `the 100k walk loads (${walk.status})`);
  const wpic = await picture(walk.page, "walk100k");
  const walkCurve = count(wpic, CURVE, 40, views);
  check(walkCurve > 2000, `the walk is drawn (${walkCurve} pixels of the curve's colour)`);
  const analysed = await waitStatus(walk.page, /^ready: 100000 control points, 99997 segments, rmf$/, 120000);
  check(!analysed.includes("analysing"), `the walk's analysis comes from the worker (${analysed})`);
  const walkPoints = await walk.page.evaluate(() => JSON.parse(document.getElementById("pathfollow-status").dataset.points ?? "[]"));
  const shown = walkPoints.filter((p) => p !== null).length;
  check(walkPoints.length === 100000 && shown > 90000, `data-points has every control point (${walkPoints.length}, ${shown} in the view)`);
  const flipsShown = await walk.page.evaluate(() => JSON.parse(document.getElementById("pathfollow-status").dataset.flips ?? "[]").length);
  check(flipsShown > 100, `the walk's flips from the worker (${flipsShown})`);
  const wpic2 = await picture(walk.page, "walk100k-analysed");
  check(count(wpic2, CURVE, 40, views) > 2000, "the walk is still drawn after its analysis");
  await walk.page.close();

  // the seat camera and a train from the address: the nose fills the bottom middle of the
  // view; then the panel's camera list, clicked, puts the orbit camera back
  const seat = await open("?camera=seat&objects=3&u=3");
  check(seat.status.startsWith("ready: 12 control points"), `camera=seat&objects=3 (${seat.status})`);
  const seatState = await seat.page.evaluate(() => {
    const d = document.getElementById("pathfollow-status").dataset;
    return [d.camera, d.objects];
  });
  check(seatState[0] === "seat" && seatState[1] === "3", `data-camera and data-objects (${seatState})`);
  const seatPic = await picture(seat.page, "seat");
  const nose = countWhere(seatPic, ([r, g, b]) => r > 120 && r > g + 50 && g > b, [350, 480, 560, 570]);
  check(nose > 2000, `the nose shows at the bottom middle from the seat (${nose} orange pixels)`);
  await seat.page.mouse.click(972, 229);
  await seat.page.waitForTimeout(500);
  await seat.page.mouse.click(960, 252);
  await seat.page.waitForTimeout(800);
  const orbit = await seat.page.evaluate(() => document.getElementById("pathfollow-status").dataset.camera);
  check(orbit === "orbit", `the panel's camera list chooses the orbit (${orbit})`);
  const orbitPic = await picture(seat.page, "seat-then-orbit");
  const after = countWhere(orbitPic, ([r, g, b]) => r > 120 && r > g + 50 && g > b, [350, 480, 560, 570]);
  check(after < nose / 4, `the orbit camera frames the path again (${after} orange pixels there)`);
  const dolly = await open("?camera=path:fixtures/s-curve.txt:object");
  const dollyCamera = await dolly.page.evaluate(() => document.getElementById("pathfollow-status").dataset.camera);
  check(dolly.status.startsWith("ready: 12 control points") && dollyCamera === "path",
    `camera=path:FILE fetches its file and rides it (${dolly.status}, ${dollyCamera})`);
  await picture(dolly.page, "dolly");
  await dolly.page.close();
  const badCamera = await open("?camera=seat:x&objects=0");
  const cameraNotes = JSON.parse(await badCamera.page.evaluate(() => document.getElementById("pathfollow-status").dataset.notes ?? "[]"));
  check(cameraNotes.some((n) => n.startsWith("camera=seat:x: ")) && cameraNotes.some((n) => n.startsWith("objects=0: ")),
    `bad camera= and objects= are notes (${JSON.stringify(cameraNotes)})`);
  await badCamera.page.close();

  for (const r of [first, frenet, ribboned, loop, glb, compare, edit, keyed, s, walk, seat]) {
    check(r.errors.length === 0, `no console errors (${r.errors.join(" | ")})`);
  }
} finally {
  await browser.close();
  server.close();
}
if (failures > 0) {
  console.log(`${failures} checks failed`);
  process.exit(1);
}
console.log("all checks passed");
