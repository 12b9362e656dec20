import { chromium } from 'playwright-core';
import { pathToFileURL } from 'node:url';
const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: ['--headless', '--no-sandbox', '--disable-gpu'] });
const page = await browser.newPage({ viewport: { width: 1300, height: 950 } });
await page.goto(pathToFileURL(process.argv[2]).href);
await page.waitForFunction(() => document.documentElement.classList.contains('ready'));
const r = await page.evaluate(async (big) => {
  const st = window.scenetree;
  if (big) {
    let seed = 1;
    const rand = () => ((seed = (seed * 16807) % 2147483647) / 2147483647);
    const many = { format: 'scenetree/scene@1', name: 'random-1000', bounds: [0, 0, 100, 60], objects: [] };
    for (let i = 0; i < 1000; i++) {
      const x = rand() * 98, y = rand() * 58;
      many.objects.push(i % 2 ? { id: `R${i}`, rect: [x, y, x + 0.3 + rand(), y + 0.3 + rand()] }
        : { id: `C${i}`, circle: { center: [x + 1, y + 1], radius: 0.2 + rand() * 0.6 } });
    }
    st.setState({ scene: many, structure: 'kdtree', options: { tree: 'build', max_depth: null, max_objects: 1 }, ray: { origin: [0.5, 59.5], direction: [1, -0.45] } });
  } else st.setState({ structure: 'kdtree', options: { tree: 'build' } });
  const out = [];
  for (let i = 0; i < 5; i++) {
    const ray = st.state().ray;
    const t0 = performance.now();
    st.setState({ ray: { ...ray, origin: [ray.origin[0] + 0.01, ray.origin[1]] } });
    const t1 = performance.now();
    document.getElementById('frame').getBoundingClientRect(); document.querySelector('#frame svg').getBBox();
    const t2 = performance.now();
    await new Promise((r) => requestAnimationFrame(() => setTimeout(r, 0)));
    const t3 = performance.now();
    out.push([t1 - t0, t2 - t1, t3 - t2].map((v) => v.toFixed(1)).join(' / '));
  }
  const svgText = document.querySelector('#frame svg').outerHTML.length;
  const t0 = performance.now(); const list = st.request({ op: 'frame', step: 0 }); const t1 = performance.now();
  const markup = document.querySelector('#frame').innerHTML; 
  return { out, svgText, elements: document.querySelectorAll('#frame svg *').length, frame: t1 - t0 };
}, process.argv[3] === 'big');
console.log(r);
await browser.close();
