// The playground (the page `scenetree playground` writes) in a real browser:
// Debian's chromium, headless, real pointer events. Its traces must be the
// command's: every change is rebuilt and retraced by the library compiled to
// WebAssembly, and `scenetree trace` on the same scene, structure and ray
// gives the same steps. Run by run.sh, which sets SCENETREE_PLAYGROUND (the
// KD1 page, or empty when the binary was built without emscripten),
// SCENETREE_PLAYGROUND_SCENE (a page of a scene), SCENETREE_BINARY and
// SCENETREE_WORK_DIR.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { chromium } from 'playwright-core';
import { commandTrace, commandGrade, sameTrace, WRONG_KD1, rightKd1 } from './playground-command.mjs';

const PAGE = process.env.SCENETREE_PLAYGROUND;
const SCENE_PAGE = process.env.SCENETREE_PLAYGROUND_SCENE;
const EXERCISE_PAGES = process.env.SCENETREE_PLAYGROUND_EXERCISES;
const BINARY = process.env.SCENETREE_BINARY;
const WORK = process.env.SCENETREE_WORK_DIR;
const SHOTS = process.env.SCENETREE_PLAYGROUND_SHOTS;
const SOURCE = process.env.SCENETREE_SOURCE_DIR;  // where the screenshots go
if (PAGE === undefined || !BINARY || !WORK) throw new Error('run me through tests/browser/run.sh');
const skip = PAGE === '' ? 'the binary was built without emscripten (no playground)' : false;

let browser;
before(async () => {
  if (skip) return;
  browser = await chromium.launch({
    executablePath: '/usr/bin/chromium',
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
});
after(async () => { await browser?.close(); });

async function open(file, { viewport = { width: 1300, height: 950 }, hash = '' } = {}) {
  const context = await browser.newContext({ viewport });
  const page = await context.newPage();
  const problems = [];
  const requests = [];
  page.on('console', (m) => { if (m.type() === 'error' || m.type() === 'warning') problems.push(`${m.type()}: ${m.text()}`); });
  page.on('pageerror', (e) => problems.push(`pageerror: ${e.message}`));
  page.on('request', (r) => requests.push(r.url()));
  await page.goto(pathToFileURL(file).href + hash);
  await page.waitForFunction(() => document.documentElement.classList.contains('ready'));
  return { context, page, problems, requests };
}

const state = (page) => page.evaluate(() => window.scenetree.state());
// A real drag: press on the element's centre, move in steps, release.
async function drag(page, selector, dx, dy) {
  const box = await page.locator(selector).boundingBox();
  assert.ok(box, `${selector} is on the page`);
  const x = box.x + box.width / 2;
  const y = box.y + box.height / 2;
  await page.mouse.move(x, y);
  await page.mouse.down();
  await page.mouse.move(x + dx / 2, y + dy / 2, { steps: 4 });
  await page.mouse.move(x + dx, y + dy, { steps: 4 });
  await page.mouse.up();
  // The last rebuild waits for an animation frame.
  await page.evaluate(() => new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(resolve))));
}

test('the KD1 page opens on the lecture\'s tree, offline, and its trace is the command\'s', { skip }, async () => {
  const { context, page, problems, requests } = await open(PAGE);
  const s = await state(page);
  assert.equal(s.structure, 'kdtree');
  assert.equal(s.options.tree, 'exercise');
  assert.equal(s.options.mode, 'lecture');
  assert.equal(s.trace.format, 'scenetree/trace@1');
  assert.equal(await page.locator('#counter').textContent(), `1 / ${s.trace.steps.length}`);
  sameTrace(s.trace, commandTrace(s, { ownTree: true }), 'KD1');
  // The frame is the library's: its header names the step, its groups are there.
  for (const group of ['header', 'scene', 'tree', 'stack', 'caption'])
    assert.equal(await page.locator(`svg [data-group="${group}"]`).count() > 0, true, `group ${group}`);
  assert.match(await page.locator('svg [data-group="header"]').textContent(), /Step 1 \/ 7/);
  assert.deepEqual(problems, []);
  assert.deepEqual(requests, [pathToFileURL(PAGE).href], 'the page itself, nothing else');
  await context.close();
});

test('dragging the origin, the direction and a body rebuilds and retraces', { skip }, async () => {
  const { context, page, problems, requests } = await open(PAGE);
  const before_ = await state(page);

  await drag(page, '[data-handle="ray-origin"]', 60, 40);
  const moved = await state(page);
  assert.ok(moved.ray.origin[0] > before_.ray.origin[0] + 0.5, 'the origin moved right');
  assert.ok(moved.ray.origin[1] < before_.ray.origin[1] - 0.3, 'and down (y up in the scene)');
  assert.deepEqual(moved.ray.direction, before_.ray.direction, 'the direction stays');
  assert.deepEqual(moved.trace.ray.origin, moved.ray.origin, 'the trace is of the new ray');
  sameTrace(moved.trace, commandTrace(moved, { ownTree: true }), 'after dragging the origin');

  await drag(page, '[data-handle="ray-direction"]', 0, 50);
  const turned = await state(page);
  assert.deepEqual(turned.ray.origin, moved.ray.origin, 'the origin stays');
  assert.ok(turned.ray.direction[1] < moved.ray.direction[1] - 0.3, 'the direction turned down');
  sameTrace(turned.trace, commandTrace(turned, { ownTree: true }), 'after dragging the direction');

  const body = turned.scene.objects.find((o) => o.rect) ?? turned.scene.objects[0];
  await drag(page, `[data-object="${body.id}"]`, -40, -30);
  const shifted = await state(page);
  const after_ = shifted.scene.objects.find((o) => o.id === body.id);
  assert.notDeepEqual(after_, body, `body ${body.id} moved`);
  if (body.rect) {
    assert.ok(after_.rect[0] < body.rect[0], 'left');
    assert.ok(after_.rect[1] > body.rect[1], 'and up');
    assert.ok(Math.abs((after_.rect[2] - after_.rect[0]) - (body.rect[2] - body.rect[0])) < 1e-9, 'the same size');
  }
  assert.deepEqual(shifted.trace.scene, shifted.scene);
  sameTrace(shifted.trace, commandTrace(shifted, { ownTree: true }), 'after dragging a body');
  if (SHOTS) await page.screenshot({ path: join(SHOTS, 'playground.png') });
  assert.deepEqual(problems, []);
  assert.equal(requests.length, 1);
  await context.close();
});

test('the URL holds the state: a link opens the same scene, structure, ray and step', { skip }, async () => {
  const first = await open(PAGE);
  // The address follows once the changes pause (150 ms).
  await first.page.waitForFunction(() => location.hash === '#step=1');
  assert.equal(new URL(first.page.url()).hash, '#step=1', 'an untouched page keeps its step only');
  await drag(first.page, '[data-handle="ray-origin"]', 60, 40);
  await first.page.locator('#language').selectOption('cs');
  await first.page.keyboard.press('ArrowRight');
  await first.page.keyboard.press('ArrowRight');
  const shown = await state(first.page);
  await first.page.waitForFunction(() => location.hash.startsWith('#step=3&'));
  const hash = new URL(first.page.url()).hash;
  assert.match(hash, /^#step=3&state=[A-Za-z0-9_-]+$/);
  const second = await open(PAGE, { hash });
  const opened = await state(second.page);
  for (const key of ['scene', 'structure', 'options', 'ray', 'trace'])
    assert.deepEqual(opened[key], shown[key], `the link's ${key}`);
  assert.equal(await second.page.locator('#counter').textContent(), `3 / ${shown.trace.steps.length}`);
  assert.match(await second.page.locator('svg [data-group="header"]').textContent(), /Krok 3/);
  // A link whose state is damaged opens the page's own scene and says so.
  const third = await open(PAGE, { hash: '#step=2&state=%%%' });
  assert.match(await third.page.locator('#status').textContent(), /cannot be read/);
  assert.equal(await third.page.locator('#counter').textContent().then((t) => t.split(' / ')[0]), '2');
  for (const o of [first, second, third]) {
    assert.deepEqual(o.problems, []);
    assert.equal(o.requests.length, 1);
    await o.context.close();
  }
});

test('every structure of the registry traces as `scenetree trace` does', { skip }, async () => {
  const { context, page, problems } = await open(SCENE_PAGE);
  const names = await page.locator('#structure option').evaluateAll((options) => options.map((o) => o.value));
  assert.ok(names.length >= 7, `the registry's structures: ${names}`);
  for (const name of names) {
    for (const mode of ['lecture', 'exact']) {
      await page.locator('#structure').selectOption(name);
      await page.locator('#mode').selectOption(mode);
      const s = await state(page);
      assert.equal(s.structure, name);
      assert.equal(s.options.mode, mode);
      sameTrace(s.trace, commandTrace(s), `${name}, ${mode}`);
    }
  }
  // A parameter through its control: the kD-tree one level deep.
  await page.locator('#structure').selectOption('kdtree');
  await page.locator('#max_depth').fill('1');
  await page.locator('#max_depth').dispatchEvent('change');
  const shallow = await state(page);
  assert.equal(shallow.options.max_depth, 1);
  assert.equal(shallow.trace.tree.stats.depth, 1);
  sameTrace(shallow.trace, commandTrace(shallow), 'kdtree, max depth 1');
  // And through setState, with a ray of its own.
  assert.equal(await page.evaluate(() => window.scenetree.setState({
    structure: 'quadtree', options: { max_depth: 3, mode: 'exact' }, ray: { origin: [0.5, 0.5], direction: [1, 0.7] } })), true);
  const set = await state(page);
  assert.equal(set.structure, 'quadtree');
  sameTrace(set.trace, commandTrace(set), 'setState');
  assert.deepEqual(problems, []);
  await context.close();
});

test('keyboard stepping, #step=N, and the language', { skip }, async () => {
  const { context, page, problems } = await open(PAGE, { hash: '#step=3' });
  const total = (await state(page)).trace.steps.length;
  const counter = () => page.locator('#counter').textContent();
  assert.equal(await counter(), `3 / ${total}`);
  await page.keyboard.press('End');
  assert.equal(await counter(), `${total} / ${total}`);
  assert.match(await page.locator('svg [data-group="header"]').textContent(), new RegExp(`Step ${total} / ${total}`));
  await page.keyboard.press('Home');
  assert.equal(await counter(), `1 / ${total}`);
  await page.keyboard.press('ArrowRight');
  await page.keyboard.press('ArrowRight');
  assert.equal(await counter(), `3 / ${total}`);
  await page.keyboard.press('ArrowLeft');
  assert.equal(await counter(), `2 / ${total}`);
  await page.waitForFunction(() => location.hash === '#step=2');
  await page.locator('#forward').focus();
  await page.keyboard.press('Enter');
  assert.equal(await counter(), `3 / ${total}`);
  await page.locator('#language').selectOption('cs');
  assert.match(await page.locator('svg [data-group="header"]').textContent(), /Krok 3/);
  assert.equal((await state(page)).options.language, 'cs');
  assert.equal(await page.locator('#forward').textContent(), 'Vpřed');
  assert.deepEqual(problems, []);
  await context.close();
});

test('a 390-pixel phone: a portrait frame, nothing wider than the screen, the handles draggable', { skip }, async () => {
  const { context, page, problems } = await open(PAGE, { viewport: { width: 390, height: 844 } });
  const width = await page.evaluate(() => document.documentElement.scrollWidth);
  assert.ok(width <= 390, `the page is ${width} px wide`);
  const viewBox = await page.locator('#frame svg').getAttribute('viewBox');
  const [, , w, h] = viewBox.split(' ').map(Number);
  assert.ok(h > w, `a portrait frame (${viewBox})`);
  const frame = await page.locator('#frame svg').boundingBox();
  assert.ok(frame.x >= 0 && frame.x + frame.width <= 390, 'the frame fits');
  for (const button of ['#first', '#back', '#play', '#forward', '#last']) {
    const box = await page.locator(button).boundingBox();
    assert.ok(box.x >= 0 && box.x + box.width <= 390, `${button} on the screen`);
    assert.ok(box.height >= 32, `${button} large enough to tap`);
  }
  const before_ = await state(page);
  await drag(page, '[data-handle="ray-origin"]', 20, 0);
  const after_ = await state(page);
  assert.ok(after_.ray.origin[0] > before_.ray.origin[0], 'the origin moved');
  sameTrace(after_.trace, commandTrace(after_, { ownTree: true }), 'phone drag');
  if (SHOTS) await page.screenshot({ path: join(SHOTS, 'playground-phone.png'), fullPage: true });
  assert.deepEqual(problems, []);
  await context.close();
});

test('point mode: a click is the point query', { skip }, async () => {
  const { context, page, problems } = await open(PAGE);
  await page.locator('#point-mode').check();
  const s = await state(page);
  const body = s.scene.objects.find((o) => o.circle);
  // Click the centre of a circle: its page position from the frame's view.
  const view = await page.evaluate(() => window.scenetree.request({ op: 'frame', step: 0 }).view);
  const svg = await page.locator('#frame svg').boundingBox();
  const k = svg.width / 1024;
  const [cx, cy] = body.circle.center;
  await page.mouse.click(svg.x + (view.left + (cx - view.world[0]) * view.scale) * k,
    svg.y + (view.top + (view.world[3] - cy) * view.scale) * k);
  const heading = await page.locator('svg [data-group="header"]').textContent();
  assert.match(heading, new RegExp(`in ${body.id}\\b`));
  assert.deepEqual(problems, []);
  await context.close();
});

test('every exercise about a structure opens, and traces as the command does', { skip: skip || !EXERCISE_PAGES }, async () => {
  const pages = readdirSync(EXERCISE_PAGES).filter((name) => name.endsWith('.html'));
  assert.ok(pages.length >= 8, `pages: ${pages}`);
  for (const name of pages) {
    const { context, page, problems } = await open(join(EXERCISE_PAGES, name));
    const s = await state(page);
    assert.equal(await page.locator('#status').textContent(), '', name);
    assert.equal(await page.locator('[data-object]').count(), s.scene.objects.length, `${name}: a handle per body`);
    sameTrace(s.trace, commandTrace(s, { ownTree: s.options.tree === 'exercise' }), name);
    assert.deepEqual(problems, [], name);
    await context.close();
  }
});

test('check my simulation: the page grades as `scenetree grade` does', { skip: skip || !SOURCE }, async () => {
  const { context, page, problems, requests } = await open(PAGE);
  assert.equal(await page.locator('#check').isVisible(), true, 'an exercise can be checked');
  const wrong = WRONG_KD1;
  const right = rightKd1();
  for (const [text, lang] of [[wrong, 'en'], [right, 'en'], [wrong, 'cs'], ['1: both; push 2 A\n2: ???', 'en']]) {
    await page.locator('#language').selectOption(lang);
    await page.locator('#submission').fill(text);
    await page.locator('#check-button').click();
    const got = await page.evaluate(() => window.scenetree.lastGrade());
    const expected = commandGrade(text, got.reveal, lang);
    assert.deepEqual(got.grade, expected.grade, `grade.json (${lang})`);
    assert.equal(got.feedback, expected.feedback, `feedback.txt (${lang})`);
    assert.equal(await page.locator('#score').textContent(),
      `${expected.grade.score} / ${expected.grade.max_score} ${lang === 'cs' ? 'bodů' : 'points'}`);
    if (expected.figures.length) {
      assert.equal(got.figure.name, expected.figures[0], 'the figure of the first mistake');
      assert.equal(await page.locator('#mistake-figure svg').count(), 1);
    } else {
      assert.equal(got.figure, null);
    }
  }
  if (SHOTS) {
    await page.locator('#language').selectOption('en');
    await page.locator('#submission').fill(wrong);
    await page.locator('#check-button').click();
    await page.locator('#check').screenshot({ path: join(SHOTS, 'playground-check.png') });
  }
  assert.deepEqual(problems, []);
  assert.equal(requests.length, 1);
  await context.close();
});

// The body's bounding box in the scene, for comparing sizes.
function extent(o) {
  if (o.rect) return o.rect;
  if (o.circle) {
    const { center: [x, y], radius: r } = o.circle;
    return [x - r, y - r, x + r, y + r];
  }
  const xs = o.polygon.map((p) => p[0]);
  const ys = o.polygon.map((p) => p[1]);
  return [Math.min(...xs), Math.min(...ys), Math.max(...xs), Math.max(...ys)];
}
const ids = async (page) => (await state(page)).scene.objects.map((o) => o.id);

test('bodies are added, resized and deleted, and every change is undone and redone', { skip }, async () => {
  const { context, page, problems, requests } = await open(PAGE);
  const original = await state(page);
  assert.equal(await page.locator('#undo').isDisabled(), true, 'nothing to undo yet');
  assert.equal(await page.locator('#delete').isDisabled(), true, 'nothing selected');

  // A rectangle: added where it covers no other body, selected, with four corner handles.
  await page.locator('#add-rect').click();
  let s = await state(page);
  assert.deepEqual(s.scene.objects.map((o) => o.id), [...original.scene.objects.map((o) => o.id), 'E']);
  const added = s.scene.objects.at(-1);
  assert.ok(added.rect, 'a rectangle');
  assert.equal(await page.locator('[data-handle="corner"]').count(), 4);
  assert.equal(await page.locator('[data-selected]').count(), 1);
  assert.equal(await page.locator('#delete').isDisabled(), false);
  sameTrace(s.trace, commandTrace(s, { ownTree: true }), 'after adding a rectangle');
  // On the exercise's tree the new body lies in the leaves its cells overlap.
  const leaves = [];
  const walk = (n) => { if (n.children) n.children.forEach(walk); else leaves.push(n.objects); };
  walk(s.trace.tree.root);
  assert.ok(leaves.some((objects) => objects.includes('E')), 'E is in a leaf');

  // Its top-right corner (index 2) dragged right and up: the opposite corner stays.
  await drag(page, '[data-handle="corner"][data-index="2"]', 40, -30);
  s = await state(page);
  const grown = s.scene.objects.find((o) => o.id === 'E');
  assert.equal(grown.rect[0], added.rect[0]);
  assert.equal(grown.rect[1], added.rect[1]);
  assert.ok(grown.rect[2] > added.rect[2] + 0.5 && grown.rect[3] > added.rect[3] + 0.3, `grown: ${grown.rect}`);
  if (SHOTS) await page.locator('#frame').screenshot({ path: join(SHOTS, 'playground-edit.png') });
  sameTrace(s.trace, commandTrace(s, { ownTree: true }), 'after resizing');

  // A circle (its radius handle) and a triangle (its vertices).
  await page.locator('#add-circle').click();
  const circle = (await state(page)).scene.objects.at(-1);
  assert.ok(circle.circle);
  // A new body is put where it covers no other (the lecture's scene has room).
  const apart = (a, b) => a[0] >= b[2] || a[2] <= b[0] || a[1] >= b[3] || a[3] <= b[1];
  for (const other of (await state(page)).scene.objects.slice(0, -1))
    assert.ok(apart(extent(circle), extent(other)), `F apart from ${other.id}`);
  await drag(page, '[data-handle="radius"]', 30, 0);
  const wider = (await state(page)).scene.objects.at(-1);
  assert.deepEqual(wider.circle.center, circle.circle.center);
  assert.ok(wider.circle.radius > circle.circle.radius + 0.3, 'a larger radius');
  await page.locator('#add-polygon').click();
  const triangle = (await state(page)).scene.objects.at(-1);
  assert.equal(triangle.polygon.length, 3);
  assert.equal(await page.locator('[data-handle="vertex"]').count(), 3);
  await drag(page, '[data-handle="vertex"][data-index="2"]', 0, -40);
  const taller = (await state(page)).scene.objects.at(-1);
  assert.ok(taller.polygon[2][1] > triangle.polygon[2][1] + 0.5, 'the apex moved up');
  assert.deepEqual(taller.polygon.slice(0, 2), triangle.polygon.slice(0, 2));
  s = await state(page);
  sameTrace(s.trace, commandTrace(s, { ownTree: true }), 'after adding a circle and a triangle');

  // Clicking a body selects it; Delete removes it.
  await page.locator('[data-object="E"]').click();
  assert.equal(await page.locator('[data-handle="corner"]').count(), 4);
  await page.keyboard.press('Delete');
  assert.deepEqual(await ids(page), [...original.scene.objects.map((o) => o.id), 'F', 'G']);
  // Clicking beside every body: no selection.
  const frameBox = await page.locator('#frame svg').boundingBox();
  await page.mouse.click(frameBox.x + 8, frameBox.y + 8);
  assert.equal(await page.locator('[data-selected]').count(), 0);
  assert.equal(await page.locator('#delete').isDisabled(), true);

  // Undo, step by step, back to the page's own scene; redo forward again.
  // Seven changes: three bodies added, three resized, one deleted (selecting is none).
  const history = [];
  for (let i = 0; i < 7; i++) {
    history.push(await ids(page));
    await page.keyboard.press('Control+z');
  }
  s = await state(page);
  assert.deepEqual(s.scene, original.scene, 'seven undos: the original scene');
  assert.deepEqual(s.trace, original.trace);
  assert.equal(await page.locator('#undo').isDisabled(), true);
  await page.locator('#redo').click();
  assert.deepEqual(await ids(page), history[6]);
  await page.keyboard.press('Control+Shift+z');
  await page.keyboard.press('Control+y');
  const redone = (await state(page)).scene.objects.find((o) => o.id === 'E');
  assert.deepEqual(redone.rect, grown.rect, 'redo brings the resized rectangle back');
  // A new change drops what could be redone.
  await page.locator('#undo').click();
  await page.locator('#add-circle').click();
  assert.equal(await page.locator('#redo').isDisabled(), true);
  // A setting is a change too.
  await page.locator('#mode').selectOption('exact');
  await page.locator('#undo').click();
  assert.equal((await state(page)).options.mode, 'lecture');
  assert.deepEqual(problems, []);
  assert.equal(requests.length, 1);
  await context.close();
});

test('a scene or exercise file dropped onto the page, or opened, is shown there', { skip: skip || !SOURCE }, async () => {
  const { context, page, problems, requests } = await open(PAGE);
  const drop = (name, text) => page.evaluate(([name_, text_]) => {
    const data = new DataTransfer();
    data.items.add(new File([text_], name_, { type: 'application/json' }));
    document.querySelector('#frame').dispatchEvent(new DragEvent('dragover', { dataTransfer: data, bubbles: true, cancelable: true }));
    document.querySelector('#frame').dispatchEvent(new DragEvent('drop', { dataTransfer: data, bubbles: true, cancelable: true }));
  }, [name, text]);
  const sceneText = readFileSync(join(SOURCE, 'exercises/scenes/sd1.json'), 'utf8');
  await drop('sd1.json', sceneText);
  await page.waitForFunction(() => window.scenetree.state().scene.name === 'sd1');
  const s = await state(page);
  assert.equal(await page.locator('#check').isVisible(), false, 'a scene has nothing to check');
  assert.match(await page.locator('#title').textContent(), /sd1/);
  sameTrace(s.trace, commandTrace(s), 'the dropped scene');
  assert.equal(await page.locator('#undo').isDisabled(), true, 'a new document starts a new history');

  // A file that is not JSON, and JSON that is not a scene: one line naming the file; nothing changes.
  await drop('notes.txt', 'hello');
  await page.waitForFunction(() => /notes\.txt/.test(document.querySelector('#status').textContent));
  assert.match(await page.locator('#status').textContent(), /^notes\.txt is not a JSON file/);
  await drop('wrong.json', '{"format": "scenetree/scene@1", "objects": [{"id": "A"}]}');
  await page.waitForFunction(() => /wrong\.json/.test(document.querySelector('#status').textContent));
  assert.match(await page.locator('#status').textContent(), /^wrong\.json: .*objects\/0/);
  assert.equal((await state(page)).scene.name, 'sd1', 'the scene shown stays');

  // An exercise names its scene by a path: alone it cannot be opened, and the line says what to add.
  await page.locator('#open-file').setInputFiles(join(SOURCE, 'exercises/KD2.json'));
  await page.waitForFunction(() => /KD2\.json/.test(document.querySelector('#status').textContent));
  assert.equal(await page.locator('#status').textContent(),
    'KD2.json reads its scene from scenes/kd2.json: drop or open kd2.json together with it.');
  // The file chooser with both: the exercise, with its check section.
  await page.locator('#open-file').setInputFiles([join(SOURCE, 'exercises/scenes/kd2.json'), join(SOURCE, 'exercises/KD2.json')]);
  await page.waitForFunction(() => /KD2/.test(document.querySelector('#title').textContent));
  assert.equal(await page.locator('#check').isVisible(), true);
  assert.match(await page.locator('#submission').inputValue(), /^exercise KD2/);
  assert.deepEqual(problems, []);
  assert.equal(requests.length, 1);
  await context.close();
});

test('clicking the tree\'s nodes in order writes the simulation\'s lines', { skip }, async () => {
  const { context, page, problems } = await open(PAGE);
  const lines = [['1', 'both; stack 2 A'], ['A', 'test A; stack 2'], ['2', 'far; stack 3'], ['3', 'both; stack 4 C'], ['C', 'test C; stack 4']];
  for (const [node, rest] of lines) {
    await page.locator(`[data-node="${node}"]`).first().click();
    await page.keyboard.type(rest);
  }
  await page.keyboard.type('\nresult C');
  assert.equal(await page.locator('#submission').inputValue(),
    `exercise KD1\n${lines.map(([node, rest]) => `${node}: ${rest}`).join('\n')}\nresult C`);
  await page.locator('#check-button').click();
  const g = (await page.evaluate(() => window.scenetree.lastGrade())).grade;
  assert.equal(g.score, g.max_score, `the lecture's answer, clicked: ${JSON.stringify(g)}`);
  assert.deepEqual(problems, []);
  await context.close();
});
