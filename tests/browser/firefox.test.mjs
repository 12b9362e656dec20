// The playground and the walkthrough player in Debian's firefox-esr,
// headless, driven over WebDriver BiDi (bidi.mjs) with real pointer and key
// events: the same page as in chromium (playground.test.mjs) must load
// offline, drag, trace as `scenetree trace`, grade as `scenetree grade` and
// fit a phone. One browser for the whole file. Run by run.sh, which sets
// SCENETREE_PLAYGROUND (empty without emscripten), SCENETREE_PLAYGROUND_SCENE,
// SCENETREE_DEMO_DIR, SCENETREE_BINARY, SCENETREE_WORK_DIR and, with
// SCENETREE_UPDATE_SCREENSHOT=1, SCENETREE_PLAYGROUND_SHOTS.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { FIREFOX, launchFirefox } from './bidi.mjs';
import { commandTrace, commandGrade, sameTrace, WRONG_KD1, rightKd1 } from './playground-command.mjs';

const PAGE = process.env.SCENETREE_PLAYGROUND;
const SCENE_PAGE = process.env.SCENETREE_PLAYGROUND_SCENE;
const DEMO = process.env.SCENETREE_DEMO_DIR;
const SHOTS = process.env.SCENETREE_PLAYGROUND_SHOTS;
if (PAGE === undefined || !DEMO || !process.env.SCENETREE_BINARY || !process.env.SCENETREE_WORK_DIR)
  throw new Error('run me through tests/browser/run.sh');
const noFirefox = existsSync(FIREFOX) ? false : `no ${FIREFOX}`;
const skip = noFirefox || (PAGE === '' ? 'the binary was built without emscripten (no playground)' : false);

let browser;
before(async () => {
  if (!noFirefox) browser = await launchFirefox();
});
after(async () => { await browser?.close(); });

async function open(file, { width = 1300, height = 950, hash = '' } = {}) {
  const page = await browser.newPage({ width, height });
  await page.goto(pathToFileURL(file).href + hash);
  await page.waitFor("document.documentElement.classList.contains('ready')");
  return page;
}

const state = (page) => page.evaluate('window.scenetree.state()');

// Offline: Firefox reports the page's own icon (`data:,`) as a request and
// not the file:// navigation; anything else would be the network.
function offline(page, file) {
  assert.deepEqual(page.requests.filter((url) => !url.startsWith('data:') && url !== pathToFileURL(file).href), [],
    'no request beyond the page itself');
}

test('Firefox: the KD1 page opens offline, traces as the command does, and the keys step', { skip }, async () => {
  const page = await open(PAGE);
  const s = await state(page);
  assert.equal(s.structure, 'kdtree');
  assert.equal(s.options.tree, 'exercise');
  const total = s.trace.steps.length;
  assert.equal(await page.text('#counter'), `1 / ${total}`);
  sameTrace(s.trace, commandTrace(s, { ownTree: true }), 'KD1 in Firefox');
  assert.match(await page.text('svg [data-group="header"]'), new RegExp(`Step 1 / ${total}`));
  await page.press('ArrowRight');
  await page.press('ArrowRight');
  assert.equal(await page.text('#counter'), `3 / ${total}`);
  assert.match(await page.text('svg [data-group="header"]'), new RegExp(`Step 3 / ${total}`));
  await page.press('ArrowLeft');
  assert.equal(await page.text('#counter'), `2 / ${total}`);
  // The address follows once the changes pause (150 ms).
  await page.waitFor("location.hash === '#step=2'");
  assert.equal(await page.evaluate('location.hash'), '#step=2');
  await page.press('End');
  assert.equal(await page.text('#counter'), `${total} / ${total}`);
  assert.deepEqual(page.problems, []);
  offline(page, PAGE);
  await page.close();
});

test('Firefox: dragging the origin, the direction and a body rebuilds and retraces', { skip }, async () => {
  const page = await open(PAGE);
  const before_ = await state(page);

  await page.drag('[data-handle="ray-origin"]', 60, 40);
  const moved = await state(page);
  assert.ok(moved.ray.origin[0] > before_.ray.origin[0] + 0.5, 'the origin moved right');
  assert.ok(moved.ray.origin[1] < before_.ray.origin[1] - 0.3, 'and down (y up in the scene)');
  assert.deepEqual(moved.ray.direction, before_.ray.direction, 'the direction stays');
  assert.deepEqual(moved.trace.ray.origin, moved.ray.origin, 'the trace is of the new ray');
  assert.notDeepEqual(moved.trace.steps, before_.trace.steps, 'another traversal');
  sameTrace(moved.trace, commandTrace(moved, { ownTree: true }), 'after dragging the origin');

  await page.drag('[data-handle="ray-direction"]', 0, 50);
  const turned = await state(page);
  assert.deepEqual(turned.ray.origin, moved.ray.origin, 'the origin stays');
  assert.ok(turned.ray.direction[1] < moved.ray.direction[1] - 0.3, 'the direction turned down');
  sameTrace(turned.trace, commandTrace(turned, { ownTree: true }), 'after dragging the direction');

  const body = turned.scene.objects.find((o) => o.rect) ?? turned.scene.objects[0];
  await page.drag(`[data-object="${body.id}"]`, -40, -30);
  const shifted = await state(page);
  const after_ = shifted.scene.objects.find((o) => o.id === body.id);
  assert.notDeepEqual(after_, body, `body ${body.id} moved`);
  if (body.rect) {
    assert.ok(after_.rect[0] < body.rect[0], 'left');
    assert.ok(after_.rect[1] > body.rect[1], 'and up');
  }
  assert.deepEqual(shifted.trace.scene, shifted.scene);
  sameTrace(shifted.trace, commandTrace(shifted, { ownTree: true }), 'after dragging a body');
  if (SHOTS) {
    await page.evaluate('window.scrollTo(0, 0)');
    writeFileSync(join(SHOTS, 'playground-firefox.png'), await page.screenshot());
  }
  assert.deepEqual(page.problems, []);
  offline(page, PAGE);
  await page.close();
});

test('Firefox: the structures of a scene trace as `scenetree trace` does', { skip }, async () => {
  const page = await open(SCENE_PAGE);
  const names = await page.evaluate("[...document.querySelectorAll('#structure option')].map((o) => o.value)");
  assert.ok(names.length >= 7, `the registry's structures: ${names}`);
  for (const [name, mode] of [['quadtree', 'lecture'], ['bvh', 'exact'], ['bsp', 'lecture'], ['grid', 'exact']]) {
    assert.ok(names.includes(name), name);
    await page.choose('#structure', name);
    await page.choose('#mode', mode);
    const s = await state(page);
    assert.equal(s.structure, name);
    assert.equal(s.options.mode, mode);
    sameTrace(s.trace, commandTrace(s), `${name}, ${mode}`);
  }
  assert.deepEqual(page.problems, []);
  offline(page, SCENE_PAGE);
  await page.close();
});

test('Firefox: the Check button grades as `scenetree grade` does', { skip }, async () => {
  const page = await open(PAGE);
  for (const text of [WRONG_KD1, rightKd1()]) {
    await page.choose('#submission', text);
    await page.click('#check-button');
    const got = await page.evaluate('window.scenetree.lastGrade()');
    assert.ok(got, 'the click graded');
    const expected = commandGrade(text, got.reveal);
    assert.deepEqual(got.grade, expected.grade, 'grade.json');
    assert.equal(got.feedback, expected.feedback, 'feedback.txt');
    assert.equal(await page.text('#score'), `${expected.grade.score} / ${expected.grade.max_score} points`);
    assert.equal(await page.evaluate("document.querySelectorAll('#mistake-figure svg').length"),
      expected.figures.length ? 1 : 0, 'the figure of the first mistake, if any');
  }
  assert.deepEqual(page.problems, []);
  await page.close();
});

test('Firefox: a 390-pixel phone, nothing wider than the screen, the origin draggable', { skip }, async () => {
  const page = await open(PAGE, { width: 390, height: 844 });
  // Firefox's scroll bar takes its width off the layout: nothing may be wider
  // than what is left.
  const { width, room } = await page.evaluate(
    '({ width: document.scrollingElement.scrollWidth, room: document.scrollingElement.clientWidth })');
  assert.ok(width <= room && room <= 390, `the page is ${width} px wide in ${room} px`);
  const viewBox = await page.evaluate("document.querySelector('#frame svg').getAttribute('viewBox')");
  const [, , w, h] = viewBox.split(' ').map(Number);
  assert.ok(h > w, `a portrait frame (${viewBox})`);
  for (const button of ['#frame svg', '#first', '#back', '#play', '#forward', '#last']) {
    const box = await page.box(button);
    assert.ok(box.x >= 0 && box.x + box.width <= 390, `${button} on the screen`);
  }
  const before_ = await state(page);
  await page.drag('[data-handle="ray-origin"]', 20, 0);
  const after_ = await state(page);
  assert.ok(after_.ray.origin[0] > before_.ray.origin[0], 'the origin moved');
  sameTrace(after_.trace, commandTrace(after_, { ownTree: true }), 'phone drag');
  assert.deepEqual(page.problems, []);
  await page.close();
});

test('Firefox: the walkthrough player opens and steps with no page error', { skip: noFirefox }, async () => {
  const page = await browser.newPage();
  const file = join(DEMO, 'index.html');
  await page.goto(pathToFileURL(file).href);
  await page.waitFor("document.documentElement.classList.contains('js')");
  const total = await page.evaluate("document.querySelectorAll('.frame').length");
  assert.ok(total > 1, `${total} frames`);
  assert.equal(await page.text('#counter'), `1 / ${total}`);
  await page.press('ArrowRight');
  assert.equal(await page.text('#counter'), `2 / ${total}`);
  assert.equal(await page.evaluate("document.querySelector('.frame.current').dataset.step"), '2');
  assert.deepEqual(page.problems, []);
  assert.deepEqual(page.requests.filter((url) => !url.startsWith('file:') && !url.startsWith('data:')), []);
  await page.close();
});
