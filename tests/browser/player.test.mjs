// The walkthrough player (index.html written by `scenetree demo` and
// `scenetree walkthrough`) in a real browser: Debian's chromium, headless.
// Run by run.sh, which sets SCENETREE_DEMO_DIR, SCENETREE_EXACT_DIR,
// SCENETREE_SCREENSHOT and SCENETREE_WORK_DIR.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, writeFileSync, mkdirSync, readdirSync } from 'node:fs';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { chromium } from 'playwright-core';

const DEMO = process.env.SCENETREE_DEMO_DIR;
const EXACT = process.env.SCENETREE_EXACT_DIR;
const SCREENSHOT = process.env.SCENETREE_SCREENSHOT;
const WORK = process.env.SCENETREE_WORK_DIR;
if (!DEMO || !EXACT || !SCREENSHOT || !WORK) throw new Error('run me through tests/browser/run.sh');

const demoTrace = JSON.parse(readFileSync(join(DEMO, 'trace.json'), 'utf8'));
const exactTrace = JSON.parse(readFileSync(join(EXACT, 'trace.json'), 'utf8'));
const pageUrl = (dir, hash = '') => pathToFileURL(join(dir, 'index.html')).href + hash;

let browser;
before(async () => {
  // Debian's chromium, never a downloaded one. The machine has no network:
  // these flags keep chromium from trying to reach one. launch() gives the
  // browser a fresh user-data-dir of its own (a new temporary profile).
  browser = await chromium.launch({
    executablePath: '/usr/bin/chromium',
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
});
after(async () => { await browser?.close(); });

// A fresh context (so fresh localStorage) with a page that records every
// error it logs and every request it makes. With `clock`, the page's timers
// run on a fake clock that the test moves (page.clock.runFor): no real waits.
async function open(url, { context: given, viewport = { width: 1440, height: 900 }, clock = false } = {}) {
  const context = given ?? await browser.newContext({ viewport });
  const page = await context.newPage();
  if (clock) await page.clock.install();
  const problems = [];
  const requests = [];
  page.on('console', (message) => {
    if (message.type() === 'error' || message.type() === 'warning') problems.push(`${message.type()}: ${message.text()}`);
  });
  page.on('pageerror', (error) => problems.push(`pageerror: ${error.message}`));
  page.on('requestfailed', (request) => problems.push(`request failed: ${request.url()}`));
  page.on('request', (request) => requests.push(request.url()));
  await page.goto(url);
  await page.waitForFunction(() => document.documentElement.classList.contains('js'));
  return { context, page, problems, requests };
}

// The node names the player shows ("node 2", "leaf A"), from the trace's tree.
function labels(trace, lang = 'en') {
  const names = new Map();
  const walk = (node) => {
    if (!node) return;
    const leaf = !node.children || node.children.length === 0;
    const kind = lang === 'cs' ? (leaf ? 'list' : 'uzel') : (leaf ? 'leaf' : 'node');
    names.set(node.id, `${kind} ${node.label}`);
    (node.children || []).forEach(walk);
  };
  walk(trace.tree.root);
  return names;
}

// The player writes the lecture's P_N as P with a subscript N.
const shown = (text) => text.replace(/P_([A-Za-z0-9]+)/g, 'P$1');
const counter = (page) => page.locator('#counter').textContent();
const caption = (page) => page.locator('#caption').textContent();
const stackShown = (page) => page.locator('#facts .fact-stack li').evaluateAll(
  (items) => items.map((li) => li.firstChild.textContent));
const currentFrame = (page) => page.locator('.frame.current').getAttribute('data-step');

async function expectStep(page, trace, n, lang = 'en') {
  const total = trace.steps.length;
  assert.equal(await counter(page), `${n} / ${total}`);
  assert.equal(await currentFrame(page), String(n));
  assert.equal(await caption(page), shown(trace.steps[n - 1].caption[lang]));
  assert.equal(await page.locator('#timeline').inputValue(), String(n));
  assert.equal(await page.locator('#step-list [aria-current="step"]').getAttribute('data-step'), String(n));
}

test('opens from file:// with the first step, no errors and no network', async () => {
  const { context, page, problems, requests } = await open(pageUrl(DEMO));
  await expectStep(page, demoTrace, 1);
  assert.equal(await page.locator('html').getAttribute('lang'), 'en');
  assert.deepEqual(requests.filter((url) => !url.startsWith('file:') && !url.startsWith('data:')), []);
  // Everything is inside the one file: no src or href pointing elsewhere.
  const outside = await page.evaluate(() => Array.from(document.querySelectorAll('[src], link[href], script[src]'))
    .map((node) => node.getAttribute('src') || node.getAttribute('href'))
    .filter((value) => !value.startsWith('data:')));
  assert.deepEqual(outside, []);
  // Several inline SVGs in one page: every id is unique.
  const duplicates = await page.evaluate(() => {
    const seen = new Set();
    const twice = [];
    for (const node of document.querySelectorAll('[id]')) {
      if (seen.has(node.id)) twice.push(node.id);
      seen.add(node.id);
    }
    return twice;
  });
  assert.deepEqual(duplicates, []);
  assert.equal(await page.locator('.frame').count(), demoTrace.steps.length);
  assert.deepEqual(problems, []);
  await context.close();
});

test('buttons: forward, back, last, first, and the slider', async () => {
  const { context, page, problems } = await open(pageUrl(DEMO));
  const total = demoTrace.steps.length;
  await page.getByRole('button', { name: 'Forward', exact: true }).click();
  await expectStep(page, demoTrace, 2);
  await page.getByRole('button', { name: 'Forward', exact: true }).click();
  await expectStep(page, demoTrace, 3);
  await page.getByRole('button', { name: 'Back', exact: true }).click();
  await expectStep(page, demoTrace, 2);
  await page.getByRole('button', { name: 'Last', exact: true }).click();
  await expectStep(page, demoTrace, total);
  // Nothing beyond the last step (the button says so: aria-disabled, still focusable).
  assert.equal(await page.locator('#forward').getAttribute('aria-disabled'), 'true');
  await page.locator('#forward').click({ force: true });
  await expectStep(page, demoTrace, total);
  await page.getByRole('button', { name: 'First', exact: true }).click();
  await expectStep(page, demoTrace, 1);
  await page.locator('#timeline').fill('5');
  await expectStep(page, demoTrace, 5);
  assert.equal(page.url().endsWith('#step=5'), true);
  assert.deepEqual(problems, []);
  await context.close();
});

test('keyboard: arrows, Home, End, space plays and pauses', async () => {
  const { context, page, problems } = await open(pageUrl(DEMO), { clock: true });
  const total = demoTrace.steps.length;
  await page.keyboard.press('ArrowRight');
  await page.keyboard.press('ArrowRight');
  await expectStep(page, demoTrace, 3);
  await page.keyboard.press('ArrowLeft');
  await expectStep(page, demoTrace, 2);
  await page.keyboard.press('End');
  await expectStep(page, demoTrace, total);
  await page.keyboard.press('Home');
  await expectStep(page, demoTrace, 1);

  await page.locator('#speed').selectOption('500');
  await page.locator('body').focus();
  await page.evaluate(() => document.activeElement.blur());
  await page.keyboard.press(' ');
  const play = page.locator('#play');
  assert.equal((await play.textContent()).trim(), 'Pause');
  await page.clock.runFor(1000);  // two steps at 0.5 s a step
  await expectStep(page, demoTrace, 3);
  await page.keyboard.press(' ');
  assert.equal((await play.textContent()).trim(), 'Play');
  await page.clock.runFor(1200);  // paused: more than two steps' time changes nothing
  await expectStep(page, demoTrace, 3);
  assert.deepEqual(problems, []);
  await context.close();
});

test('playing stops at the last step', async () => {
  const { context, page, problems } = await open(pageUrl(DEMO, `#step=${demoTrace.steps.length - 1}`));
  await page.locator('#speed').selectOption('500');
  await page.getByRole('button', { name: 'Play', exact: true }).click();
  await page.waitForFunction(() => document.querySelector('#play .label').textContent === 'Play', null, { timeout: 5000 });
  await expectStep(page, demoTrace, demoTrace.steps.length);
  assert.deepEqual(problems, []);
  await context.close();
});

test('the list of steps: every caption, the current one marked, a click jumps there', async () => {
  const { context, page, problems } = await open(pageUrl(DEMO));
  const texts = await page.locator('#step-list .step-link .text').allTextContents();
  assert.deepEqual(texts, demoTrace.steps.map((step) => shown(step.caption.en)));
  await page.locator('#step-list .step-link[data-step="6"]').click();
  await expectStep(page, demoTrace, 6);
  assert.equal(await page.locator('#step-list [aria-current]').count(), 1);
  assert.deepEqual(problems, []);
  await context.close();
});

for (const [name, dir, trace, lang] of [['demo (lecture)', DEMO, demoTrace, 'en'], ['exact with the mailbox, Czech', EXACT, exactTrace, 'cs']]) {
  test(`every step's stack, node, tests and result as text: ${name}`, async () => {
    const { context, page, problems } = await open(pageUrl(dir));
    assert.equal(await page.locator('html').getAttribute('lang'), lang);
    const names = labels(trace, lang);
    for (let i = 0; i < trace.steps.length; ++i) {
      const step = trace.steps[i];
      if (i > 0) await page.keyboard.press('ArrowRight');
      await expectStep(page, trace, i + 1, lang);
      // The stack bottom first, top last, as the notation writes it.
      const expected = (step.stack || []).map((id) => names.get(id));
      assert.deepEqual(await stackShown(page), expected, `stack of step ${i + 1}`);
      // The top is the last entry, and only it carries the badge.
      const badges = await page.locator('#facts .fact-stack li').evaluateAll(
        (items) => items.map((li) => li.querySelector('.badge') !== null));
      assert.deepEqual(badges, expected.map((_, k) => k === expected.length - 1), `top of step ${i + 1}`);
      // The node being processed.
      if (step.node !== undefined) {
        const node = await page.locator('#facts .fact-node .node-name').textContent();
        assert.equal(node, names.get(step.node), `node of step ${i + 1}`);
      }
      // The objects tested, with hit or miss and t.
      const rows = await page.locator('#facts table.tested tbody tr').evaluateAll((trs) => trs.map((tr) => ({
        object: tr.cells[0].textContent,
        hit: tr.cells[1].classList.contains('hit'),
        t: tr.cells[2].textContent,
        cached: tr.cells[1].querySelector('.badge') !== null,
      })));
      const format = (t) => (lang === 'cs' ? t.toFixed(2).replace('.', ',') : t.toFixed(2));
      assert.deepEqual(rows, (step.tested || []).map((test) => ({
        object: test.object, hit: test.hit, t: test.hit ? format(test.t) : '—', cached: test.cached === true,
      })), `tested in step ${i + 1}`);
      // The result, once found.
      const result = await page.locator('#facts .fact-result dd').textContent();
      if (step.action === 'done' || step.accepted) {
        assert.match(result, new RegExp(`^${trace.result.object} `), `result at step ${i + 1}`);
      } else {
        assert.match(result, lang === 'cs' ? /zatím nenalezen/ : /not found yet/, `result at step ${i + 1}`);
      }
    }
    assert.deepEqual(problems, []);
    await context.close();
  });
}

test('a deep link opens its step, paused; the address follows the step', async () => {
  const { context, page, problems } = await open(pageUrl(DEMO, '#step=4'), { clock: true });
  await expectStep(page, demoTrace, 4);
  assert.equal((await page.locator('#play').textContent()).trim(), 'Play');
  await page.clock.runFor(2500);  // longer than one step at the default speed
  await expectStep(page, demoTrace, 4);
  await page.keyboard.press('ArrowRight');
  assert.equal(new URL(page.url()).hash, '#step=5');
  // The frame shown is the frame headed "Step 5 / 7".
  const label = await page.locator('.frame.current svg[data-lang="en"]').getAttribute('aria-label');
  assert.equal(label, `Step 5 / ${demoTrace.steps.length}`);
  // Changing the address jumps too; a step beyond the last shows the last.
  await page.evaluate(() => { location.hash = '#step=2'; });
  await page.waitForFunction(() => document.getElementById('counter').textContent.startsWith('2 /'));
  await expectStep(page, demoTrace, 2);
  const { page: far, problems: farProblems } = await open(pageUrl(DEMO, '#step=99'), { context });
  await expectStep(far, demoTrace, demoTrace.steps.length);
  assert.deepEqual(problems, []);
  assert.deepEqual(farProblems, []);
  await context.close();
});

test('the language switch: Czech captions, frames and labels; the choice persists', async () => {
  const { context, page, problems } = await open(pageUrl(DEMO, '#step=3'));
  const visibleFrameLang = () => page.locator('.frame.current svg').evaluateAll(
    (svgs) => svgs.filter((svg) => getComputedStyle(svg).display !== 'none').map((svg) => svg.getAttribute('data-lang')));
  assert.deepEqual(await visibleFrameLang(), ['en']);
  await page.getByRole('button', { name: 'Čeština', exact: true }).click();
  assert.equal(await page.locator('html').getAttribute('lang'), 'cs');
  await expectStep(page, demoTrace, 3, 'cs');
  assert.deepEqual(await visibleFrameLang(), ['cs']);
  assert.equal(await page.getByRole('button', { name: 'Čeština', exact: true }).getAttribute('aria-pressed'), 'true');
  assert.equal((await page.locator('#forward').textContent()).trim(), 'Vpřed');
  assert.equal(await page.locator('#facts .fact-stack dt').textContent(), 'Zásobník (dno první, vrchol poslední)');
  const list = await page.locator('#step-list .step-link .text').allTextContents();
  assert.deepEqual(list, demoTrace.steps.map((step) => shown(step.caption.cs)));

  await page.reload();
  await page.waitForFunction(() => document.documentElement.classList.contains('js'));
  assert.equal(await page.locator('html').getAttribute('lang'), 'cs');
  await expectStep(page, demoTrace, 3, 'cs');
  await page.getByRole('button', { name: 'English', exact: true }).click();
  await expectStep(page, demoTrace, 3, 'en');
  assert.deepEqual(await visibleFrameLang(), ['en']);
  assert.deepEqual(problems, []);
  await context.close();
});

test('usable by keyboard alone: labelled controls, visible focus, a live caption', async () => {
  const { context, page, problems } = await open(pageUrl(DEMO));
  const unnamed = await page.evaluate(() => Array.from(document.querySelectorAll('button, input, select'))
    .filter((node) => {
      const labelled = node.labels && node.labels.length > 0;
      return !labelled && !(node.getAttribute('aria-label') || node.textContent.trim());
    }).map((node) => node.outerHTML));
  assert.deepEqual(unnamed, []);
  assert.equal(await page.locator('#caption').getAttribute('aria-live'), 'polite');
  assert.equal(await page.locator('button:not([type="button"])').count(), 0);

  // Tab to "Forward" and press it with Enter and with space.
  let found = false;
  for (let i = 0; i < 12 && !found; ++i) {
    await page.keyboard.press('Tab');
    found = await page.evaluate(() => document.activeElement && document.activeElement.id === 'forward');
  }
  assert.ok(found, 'Tab reaches the Forward button');
  const outline = await page.evaluate(() => {
    const style = getComputedStyle(document.activeElement);
    return { style: style.outlineStyle, width: parseFloat(style.outlineWidth) };
  });
  assert.notEqual(outline.style, 'none');
  assert.ok(outline.width >= 2, `focus outline ${outline.width}px`);
  await page.keyboard.press('Enter');
  await expectStep(page, demoTrace, 2);
  await page.keyboard.press(' ');
  await expectStep(page, demoTrace, 3);
  assert.equal((await page.locator('#play').textContent()).trim(), 'Play');
  // Arrow keys still step while a button has the focus.
  await page.keyboard.press('ArrowLeft');
  await expectStep(page, demoTrace, 2);
  assert.deepEqual(problems, []);
  await context.close();
});

test('fields the player does not know are shown, not dropped', async () => {
  // A trace from a later version: a new field in a step, a new action.
  const html = readFileSync(join(DEMO, 'index.html'), 'utf8');
  const marker = '<script type="application/json" id="scenetree-trace">';
  const start = html.indexOf(marker) + marker.length;
  const end = html.indexOf('</script>', start);
  const trace = JSON.parse(html.slice(start, end));
  trace.steps[1].x_future = { weight: 0.25, note: 'a <b>new</b> field' };
  trace.steps[2].action = 'teleport';
  const json = JSON.stringify(trace).replace(/</g, '\\u003c');
  const dir = join(WORK, 'future');
  mkdirSync(dir, { recursive: true });
  writeFileSync(join(dir, 'index.html'), html.slice(0, start) + json + html.slice(end));

  const { context, page, problems } = await open(pageUrl(dir, '#step=2'));
  await page.locator('#details summary').click();
  const rows = await page.locator('#details-body table.fields tbody tr').evaluateAll(
    (trs) => Object.fromEntries(trs.map((tr) => [tr.cells[0].textContent, tr.cells[1].textContent])));
  assert.equal(rows.x_future, '{"weight":0.25,"note":"a <b>new</b> field"}');
  for (const key of Object.keys(trace.steps[1])) assert.ok(key in rows, `field ${key} shown`);
  assert.equal(await page.locator('#details-body b').count(), 0, 'text is escaped');
  await page.keyboard.press('ArrowRight');
  assert.match(await page.locator('#panel-heading').textContent(), /teleport/);
  const action = await page.locator('#details-body table.fields tbody tr').evaluateAll(
    (trs) => trs.find((tr) => tr.cells[0].textContent === 'action').cells[1].textContent);
  assert.equal(action, 'teleport');
  assert.deepEqual(problems, []);
  await context.close();
});

test('the print view is a handout: one step per page', async () => {
  const { context, page, problems } = await open(pageUrl(DEMO));
  await page.emulateMedia({ media: 'print' });
  const shown = await page.locator('.frame').evaluateAll((frames) => frames.filter((f) => getComputedStyle(f).display !== 'none').length);
  assert.equal(shown, demoTrace.steps.length);
  assert.equal(await page.locator('.controls').evaluate((n) => getComputedStyle(n).display), 'none');
  const pdf = await page.pdf({ preferCSSPageSize: true });
  const pages = (pdf.toString('latin1').match(/\/Type\s*\/Page(?![s\w])/g) || []).length;
  assert.equal(pages, demoTrace.steps.length);
  assert.deepEqual(problems, []);
  await context.close();
});

// Decodes PNG screenshots in the page (canvas) and measures them there:
// `differing` counts the pixels where two images differ clearly; `colours`
// and `dark` tell a picture from a blank page.
async function measure(page, pngs) {
  return page.evaluate(async (sources) => {
    const read = async (src) => {
      const image = new Image();
      image.src = src;
      await image.decode();
      const canvas = document.createElement('canvas');
      canvas.width = image.width;
      canvas.height = image.height;
      const context = canvas.getContext('2d');
      context.drawImage(image, 0, 0);
      return context.getImageData(0, 0, image.width, image.height);
    };
    const images = [];
    for (const src of sources) images.push(await read(src));
    const [a, b] = images;
    const result = { width: a.width, height: a.height, colours: 0, dark: 0, differing: null };
    const colours = new Set();
    for (let i = 0; i < a.data.length; i += 4) {
      const [r, g, bl] = [a.data[i], a.data[i + 1], a.data[i + 2]];
      colours.add(((r >> 4) << 8) | ((g >> 4) << 4) | (bl >> 4));
      if (r + g + bl < 200) ++result.dark;
    }
    result.colours = colours.size;
    if (b) {
      result.sameSize = a.width === b.width && a.height === b.height;
      let differing = 0;
      for (let i = 0; result.sameSize && i < a.data.length; i += 4) {
        const d = Math.abs(a.data[i] - b.data[i]) + Math.abs(a.data[i + 1] - b.data[i + 1]) + Math.abs(a.data[i + 2] - b.data[i + 2]);
        if (d > 48) ++differing;
      }
      result.differing = differing;
    }
    return result;
  }, pngs.map((png) => `data:image/png;base64,${png.toString('base64')}`));
}

test('the inline frames look like the frame files', async () => {
  const context = await browser.newContext({ viewport: { width: 1280, height: 720 } });
  const blank = await context.newPage();
  const files = readdirSync(join(DEMO, 'frames')).filter((name) => name.endsWith('.svg')).sort();
  assert.equal(files.length, demoTrace.steps.length);
  for (const k of [0, 3, files.length - 1]) {
    const svg = readFileSync(join(DEMO, 'frames', files[k]));
    await blank.setContent(`<body style="margin:0"><img style="display:block;width:1024px;height:576px" src="data:image/svg+xml;base64,${svg.toString('base64')}"></body>`);
    await blank.locator('img').evaluate((img) => img.decode());
    const expected = await blank.locator('img').screenshot();

    const { page, problems } = await open(pageUrl(DEMO, `#step=${k + 1}`), { context });
    await page.addStyleTag({ content: '.frame.current .frame-svg { position: fixed; left: 0; top: 0; z-index: 100; width: 1024px !important; height: 576px !important; }' });
    const actual = await page.locator('.frame.current svg[data-lang="en"]').screenshot();
    const m = await measure(blank, [expected, actual]);
    assert.ok(m.sameSize, 'the same size');
    assert.ok(m.colours > 20, `step ${k + 1}: a picture (${m.colours} colours)`);
    assert.ok(m.differing / (m.width * m.height) < 0.002, `step ${k + 1}: ${m.differing} pixels differ`);
    assert.deepEqual(problems, []);
    await page.close();
  }
  await context.close();
});

test('screenshot of the player (for the docs) is not blank', async () => {
  const { context, page, problems } = await open(pageUrl(DEMO, '#step=6'), { viewport: { width: 1440, height: 900 } });
  const png = await page.screenshot({ path: SCREENSHOT });
  const m = await measure(page, [png]);
  assert.equal(m.width, 1440);
  assert.ok(m.colours > 30, `${m.colours} colours`);
  assert.ok(m.dark > 5000, `${m.dark} dark pixels (text and lines)`);
  assert.deepEqual(problems, []);
  await context.close();
});
