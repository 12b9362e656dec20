// The playground's browser benchmark: how long a change takes in the page
// (Debian's chromium, headless), median of 15 drags of the ray's origin (5 for 1,000 bodies).
//   node tests/browser/playground-bench.mjs PAGE.html
// For each scene and structure: the rebuild and retrace (the session's
// "update"), the frame's layout ("frame", a display list) and the whole
// setState (both, the JSON across, the SVG painted into the page, and the
// browser's style and layout of it, forced by reading its size). Scenes: the page's
// own, and 1,000 random bodies in a 100 x 60 scene. Not a test: it prints
// a table for docs/performance.md.
import { chromium } from 'playwright-core';
import { pathToFileURL } from 'node:url';

const file = process.argv[2];
if (!file) throw new Error('usage: node playground-bench.mjs PAGE.html');
const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: ['--headless', '--no-sandbox', '--disable-gpu'] });
const page = await browser.newPage({ viewport: { width: 1300, height: 950 } });
await page.goto(pathToFileURL(file).href);
await page.waitForFunction(() => document.documentElement.classList.contains('ready'));

const results = await page.evaluate(() => {
  const st = window.scenetree;
  const median = (xs) => xs.sort((a, b) => a - b)[Math.floor(xs.length / 2)];
  // A fixed pseudo-random scene: the same bodies on every run.
  let seed = 1;
  const rand = () => ((seed = (seed * 16807) % 2147483647) / 2147483647);
  const many = { format: 'scenetree/scene@1', name: 'random-1000', bounds: [0, 0, 100, 60], objects: [] };
  for (let i = 0; i < 1000; i++) {
    const x = rand() * 98;
    const y = rand() * 58;
    many.objects.push(i % 2 ? { id: `R${i}`, rect: [x, y, x + 0.3 + rand(), y + 0.3 + rand()] }
      : { id: `C${i}`, circle: { center: [x + 1, y + 1], radius: 0.2 + rand() * 0.6 } });
  }
  const own = st.state().scene;
  const rows = [];
  for (const [name, scene, runs] of [[own.name || 'page', own, 15], ['1,000 bodies', many, 5]]) {
    for (const structure of ['kdtree', 'quadtree', 'bvh', 'grid', 'bsp', 'circletree', 'obbtree']) {
      if (!st.setState({ scene, structure, options: { tree: 'build', max_depth: null, max_objects: 1 },
        ray: { origin: [scene.bounds[0] + 0.5, scene.bounds[3] - 0.5], direction: [1, -0.45] } })) continue;
      const update = [];
      const frame = [];
      const whole = [];
      for (let i = 0; i < runs; i++) {
        const ray = { origin: [scene.bounds[0] + 0.5 + i * 0.01, scene.bounds[3] - 0.5], direction: [1, -0.45] };
        let t = performance.now();
        st.request({ op: 'update', ray });
        update.push(performance.now() - t);
        t = performance.now();
        st.request({ op: 'frame', step: 0 });
        frame.push(performance.now() - t);
        t = performance.now();
        st.setState({ ray: { ...ray, origin: [ray.origin[0] + 0.005, ray.origin[1]] } });
        document.getElementById('frame').getBoundingClientRect();
        whole.push(performance.now() - t);
      }
      rows.push({ scene: name, structure, steps: st.state().trace.steps.length,
        update: median(update), frame: median(frame), whole: median(whole) });
    }
  }
  return rows;
});
console.log('| scene | structure | steps | rebuild + retrace (ms) | frame layout (ms) | whole change, painted (ms) |');
console.log('|---|---|---|---|---|---|');
for (const r of results)
  console.log(`| ${r.scene} | ${r.structure} | ${r.steps} | ${r.update.toFixed(1)} | ${r.frame.toFixed(1)} | ${r.whole.toFixed(1)} |`);
await browser.close();
