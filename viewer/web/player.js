// scenetree walkthrough player: steps through the frames of a trace, shows
// each step's state as text, in English or Czech. Plain JS, no dependencies;
// all data comes from the trace embedded in the page.
'use strict';
(() => {
  const STRINGS = {
    en: {
      skip: 'Skip to the controls',
      controls: 'Walkthrough controls',
      first: 'First', back: 'Back', play: 'Play', pause: 'Pause', forward: 'Forward', last: 'Last',
      speed: 'Speed',
      speed_slow: 'slow (4 s a step)', speed_normal: 'normal (2 s a step)',
      speed_fast: 'fast (1 s a step)', speed_faster: 'very fast (0.5 s a step)',
      speed_slow_short: '4 s/step', speed_normal_short: '2 s/step',
      speed_fast_short: '1 s/step', speed_faster_short: '0.5 s/step',
      enlarge: 'Enlarge the picture', unzoom: 'Close the enlarged picture', zoomed: 'The picture, enlarged',
      zoom_hint: 'Pinch to zoom, drag to move, tap to close.',
      timeline: 'Timeline: go to step',
      step: 'Step', of: 'of',
      stack: 'Stack (bottom first, top last)', stack_empty: 'empty', top: 'top',
      node: 'Node being processed', no_node: 'none in this step',
      pushed: 'pushed', nothing_pushed: 'nothing pushed',
      tested: 'Objects tested', tested_none: 'no object tested in this step',
      object: 'Object', outcome: 'Hit or miss', hit: 'hit', miss: 'miss', cached: 'remembered (mailbox)',
      result: 'Result', pending: 'not found yet', best: 'nearest hit so far',
      no_hit: 'the ray hits nothing', truth: 'the true closest hit',
      at: 'at', point: 'point',
      details: 'Every field of this step', field: 'Field', value: 'Value',
      all_steps: 'All steps',
      keys: 'Keys: ← → step, Home / End first / last, space play / pause.',
      footer: 'Made with scenetree. Print this page for a handout: one step per page.',
      leaf: 'leaf', inner: 'node',
      actions: { start: 'start', inner: 'inner node', leaf: 'leaf', prune: 'pruned', done: 'done' },
      cases: { near: '6.1: only the near child', far: '6.2: only the far child', both: '6.3: the far child, then the near child' },
      case: 'case',
      structures: { kdtree: 'kD-tree', quadtree: 'quadtree', bvh: 'BVH', grid: 'grid', bsp: 'BSP tree', circletree: 'circle tree', obbtree: 'OBB tree' },
      modes: { lecture: "the lecture's algorithm", exact: 'exact (the true closest hit)' },
      mailbox: 'mailbox',
      steps_count: (n) => `${n} steps`,
      no_trace: 'This page holds no readable trace.',
    },
    cs: {
      skip: 'Přeskočit na ovládání',
      controls: 'Ovládání průchodu',
      first: 'První', back: 'Zpět', play: 'Přehrát', pause: 'Pozastavit', forward: 'Vpřed', last: 'Poslední',
      speed: 'Rychlost',
      speed_slow: 'pomalu (4 s na krok)', speed_normal: 'normálně (2 s na krok)',
      speed_fast: 'rychle (1 s na krok)', speed_faster: 'velmi rychle (0,5 s na krok)',
      speed_slow_short: '4 s/krok', speed_normal_short: '2 s/krok',
      speed_fast_short: '1 s/krok', speed_faster_short: '0,5 s/krok',
      enlarge: 'Zvětšit obrázek', unzoom: 'Zavřít zvětšený obrázek', zoomed: 'Zvětšený obrázek',
      zoom_hint: 'Dvěma prsty přiblížit, tažením posunout, klepnutím zavřít.',
      timeline: 'Časová osa: přejít na krok',
      step: 'Krok', of: 'z',
      stack: 'Zásobník (dno první, vrchol poslední)', stack_empty: 'prázdný', top: 'vrchol',
      node: 'Zpracovávaný uzel', no_node: 'v tomto kroku žádný',
      pushed: 'vloženo', nothing_pushed: 'nic se nevkládá',
      tested: 'Testovaná tělesa', tested_none: 'v tomto kroku se žádné těleso netestuje',
      object: 'Těleso', outcome: 'Protnuto', hit: 'protnuto', miss: 'neprotnuto', cached: 'zapamatováno',
      result: 'Výsledek', pending: 'zatím nenalezen', best: 'zatím nejbližší průsečík',
      no_hit: 'paprsek nic neprotíná', truth: 'skutečně nejbližší průsečík',
      at: 'v', point: 'bod',
      details: 'Všechna pole tohoto kroku', field: 'Pole', value: 'Hodnota',
      all_steps: 'Všechny kroky',
      keys: 'Klávesy: ← → krok, Home / End první / poslední, mezerník přehrát / pozastavit.',
      footer: 'Vytvořeno nástrojem scenetree. Vytištěním stránky vznikne podklad: jeden krok na stránku.',
      leaf: 'list', inner: 'uzel',
      actions: { start: 'začátek', inner: 'vnitřní uzel', leaf: 'list', prune: 'zahozeno', done: 'konec' },
      cases: { near: '6(1): jen bližší potomek', far: '6(2): jen vzdálenější potomek', both: '6(3): vzdálenější, pak bližší potomek' },
      case: 'případ',
      structures: { kdtree: 'kD-strom', quadtree: 'kvadrantový strom', bvh: 'BVH', grid: 'mřížka', bsp: 'strom BSP', circletree: 'strom kružnic', obbtree: 'strom OBB' },
      modes: { lecture: 'algoritmus z přednášky', exact: 'přesný (skutečně nejbližší průsečík)' },
      mailbox: 'pamatování testů',
      steps_count: (n) => `kroků: ${n}`,
      no_trace: 'Tato stránka neobsahuje čitelný záznam průchodu.',
    },
  };
  const LANGS = Object.keys(STRINGS);
  const STORAGE_KEY = 'scenetree.player.language';

  const $ = (id) => document.getElementById(id);
  const root = document.documentElement;

  let trace = {};
  try {
    trace = JSON.parse($('scenetree-trace').textContent) || {};
  } catch (error) {
    console.error('scenetree player: the embedded trace is not JSON:', error);
  }
  const steps = Array.isArray(trace.steps) ? trace.steps : [];
  const total = steps.length;
  const figures = Array.from(document.querySelectorAll('#frames .frame'));

  // Nodes of any structure's tree, by id: every object with an "id" that is
  // reached through "root" and "children".
  const nodes = new Map();
  const collect = (node) => {
    if (!node || typeof node !== 'object') return;
    if (node.id !== undefined) nodes.set(node.id, node);
    if (Array.isArray(node.children)) node.children.forEach(collect);
  };
  collect(trace.tree && trace.tree.root);

  let lang = LANGS.includes(root.dataset.initialLang) ? root.dataset.initialLang : 'en';
  try {
    const stored = window.localStorage.getItem(STORAGE_KEY);
    if (LANGS.includes(stored)) lang = stored;
  } catch (_) { /* storage may be disabled: keep the page's language */ }

  let current = 0;
  let timer = null;

  const s = () => STRINGS[lang];

  // ---- formatting ---------------------------------------------------------
  const isNumber = (x) => typeof x === 'number' && Number.isFinite(x);
  const num = (x) => {
    if (!isNumber(x)) return String(x);
    const text = x.toFixed(2);
    return lang === 'cs' ? text.replace('.', ',') : text;
  };
  const point = (p) => {
    if (!Array.isArray(p) || p.length !== 2) return JSON.stringify(p);
    return lang === 'cs' ? `[${num(p[0])}; ${num(p[1])}]` : `(${num(p[0])}, ${num(p[1])})`;
  };
  const caption = (step) => {
    const c = step && step.caption;
    if (typeof c === 'string') return c;
    if (!c || typeof c !== 'object') return '';
    return c[lang] || c.en || Object.values(c).find((v) => typeof v === 'string') || '';
  };
  // "node 2", "leaf A": a stack entry is a node id (or, in a future trace,
  // an object with a "node" member); `label` is the step's own label.
  const nodeName = (entry, label) => {
    const id = entry && typeof entry === 'object' && 'node' in entry ? entry.node : entry;
    const node = nodes.get(id);
    if (!node) {
      if (label !== undefined) return String(label);
      return typeof id === 'object' ? JSON.stringify(id) : `#${id}`;
    }
    const leaf = !Array.isArray(node.children) || node.children.length === 0;
    const name = label !== undefined ? label : node.label !== undefined ? node.label : id;
    return `${leaf ? s().leaf : s().inner} ${name}`;
  };
  const hitText = (hit) => {
    if (!hit || typeof hit !== 'object' || hit.hit === false || hit.object == null) return s().no_hit;
    let text = `${hit.object}`;
    if (isNumber(hit.t)) text += ` ${s().at} t = ${num(hit.t)}`;
    if (Array.isArray(hit.point)) text += `, ${s().point} ${point(hit.point)}`;
    return text;
  };
  // The lecture's points P_N, P_F, P_2 with their subscripts.
  const rich = (text) => {
    const fragment = document.createDocumentFragment();
    let last = 0;
    for (const match of String(text).matchAll(/P_([A-Za-z0-9]+)/g)) {
      fragment.append(text.slice(last, match.index), 'P');
      const sub = document.createElement('sub');
      sub.textContent = match[1];
      fragment.append(sub);
      last = match.index + match[0].length;
    }
    fragment.append(String(text).slice(last));
    return fragment;
  };
  const stepHeading = (index) => `${s().step} ${index + 1} / ${total}`;

  const el = (tag, props = {}, ...children) => {
    const node = document.createElement(tag);
    for (const [key, value] of Object.entries(props)) {
      if (key === 'text') node.textContent = value;
      else if (key === 'class') node.className = value;
      else node.setAttribute(key, value);
    }
    for (const child of children) if (child != null) node.append(child);
    return node;
  };

  // ---- the state of a step, as text ---------------------------------------
  // A scene graph's evaluation step: the node, the transform stack (bottom
  // first, as the trace and the notation write it) with its product, the state and the lights in force.
  const SG = {
    en: { node: 'Node', through: 'through pointer', transforms: 'Transform stack (bottom first, top last)',
      identity: 'empty: the identity I', product: 'product', state: 'State',
      state_default: 'the default appearance', lights: 'Lights in force', none: 'none' },
    cs: { node: 'Uzel', through: 'přes ukazatel', transforms: 'Zásobník transformací (dno první, vrchol poslední)',
      identity: 'prázdný: identita I', product: 'složení', state: 'Stav',
      state_default: 'výchozí vzhled', lights: 'Působící světla', none: 'žádná' },
  };
  function sceneGraphFacts(step) {
    const t = SG[lang] || SG.en;
    const list = el('dl', { class: 'fact-list' });
    const add = (cls, term, ...content) => {
      list.append(el('div', { class: `fact ${cls}` }, el('dt', { text: term }), el('dd', {}, ...content)));
    };
    const named = (entry) => (entry && entry.id) || (entry && Array.isArray(entry.path) ? entry.path.join('/') : '') ||
      (entry && entry.node !== undefined ? `#${entry.node}` : '?');
    if (step.node !== undefined && step.node !== null) {
      const parts = [el('strong', { class: 'node-name', text: `${step.type || ''} ${named(step)}`.trim() })];
      if (step.through !== undefined && step.through !== null)
      {
        // The pointer's own step names it.
        const use = steps.find((other) => other && other.node === step.through && other.id);
        parts.push(el('span', { class: 'numbers', text: `${t.through} ${use ? use.id : '#' + step.through}` }));
      }
      add('fact-node', t.node, ...parts);
    }
    const stack = Array.isArray(step.transforms) ? step.transforms : [];
    const items = el('ol', { class: 'stack-list' });
    stack.forEach((entry, k) => {
      const matrix = Array.isArray(entry.matrix) ? ` [${entry.matrix.map((x) => num(x)).join(' ')}]` : '';
      const item = el('li', { text: named(entry) + matrix });
      if (k === stack.length - 1) item.append(el('span', { class: 'badge', text: s().top }));
      items.append(item);
    });
    add('fact-stack', t.transforms, stack.length ? items : el('span', { class: 'muted', text: t.identity }),
      el('span', { class: 'pushed', text: `${t.product}: ${step.product || 'I'}` }));
    const look = step.state && step.state.appearance ? step.state.appearance : {};
    const keys = Object.keys(look);
    add('fact-state', t.state, el('span', {
      text: keys.length ? keys.map((k) => `${k} ${look[k]}`).join(', ') : t.state_default,
    }));
    const known = trace.result && Array.isArray(trace.result.lights) ? trace.result.lights : [];
    const lights = Array.isArray(step.lights) ? step.lights.map((i) => (typeof i === 'string' ? i : (known[i] && known[i].name) || `#${i}`)) : [];
    add('fact-lights', t.lights, el('span', { text: lights.length ? lights.join(', ') : t.none }));
    return list;
  }

  function facts(step) {
    if (trace.structure === 'scenegraph') return sceneGraphFacts(step);
    const list = el('dl', { class: 'fact-list' });
    const add = (cls, term, ...content) => {
      list.append(el('div', { class: `fact ${cls}` }, el('dt', { text: term }), el('dd', {}, ...content)));
    };

    // The stack bottom first, top last: as the trace and the notation write
    // it ("stack 2 A": A on top), the top marked.
    const stack = Array.isArray(step.stack) ? step.stack : null;
    if (stack) {
      const items = el('ol', { class: 'stack-list' });
      stack.forEach((entry, k) => {
        const item = el('li', { text: nodeName(entry) });
        if (k === stack.length - 1) item.append(el('span', { class: 'badge', text: s().top }));
        items.append(item);
      });
      add('fact-stack', s().stack, stack.length ? items : el('span', { class: 'muted', text: s().stack_empty }));
    }

    // The node popped in this step, with its interval and what it pushed.
    if (step.node !== undefined && step.node !== null) {
      const parts = [el('strong', { class: 'node-name', text: nodeName(step.node, step.label) })];
      const numbers = [];
      if (isNumber(step.t_enter)) numbers.push(`P_N: t = ${num(step.t_enter)}`);
      if (isNumber(step.t_exit)) numbers.push(`P_F: t = ${num(step.t_exit)}`);
      if (isNumber(step.t_split)) {
        // P_2 is where the ray crosses the cut of node 2.
        const point = /^[A-Za-z0-9]+$/.test(String(step.label)) ? `P_${step.label}` : 'P';
        numbers.push(`${point}: t = ${num(step.t_split)}`);
      }
      if (numbers.length) parts.push(el('span', { class: 'numbers' }, rich(numbers.join(' · '))));
      if (typeof step.case === 'string')
        parts.push(el('span', { class: 'case', text: `${s().case} ${s().cases[step.case] || step.case}` }));
      if (Array.isArray(step.pushed))
        parts.push(el('span', {
          class: 'pushed',
          text: step.pushed.length ? `${s().pushed}: ${step.pushed.map((id) => nodeName(id)).join(', ')}` : s().nothing_pushed,
        }));
      add('fact-node', s().node, ...parts);
    } else {
      add('fact-node', s().node, el('span', { class: 'muted', text: s().no_node }));
    }

    // The objects tested here.
    if (Array.isArray(step.tested) && step.tested.length) {
      const table = el('table', { class: 'tested' },
        el('thead', {}, el('tr', {},
          el('th', { scope: 'col', text: s().object }),
          el('th', { scope: 'col', text: s().outcome }),
          el('th', { scope: 'col', text: 't' }))));
      const body = el('tbody');
      for (const test of step.tested) {
        const hit = test && test.hit === true;
        const outcome = el('td', { class: hit ? 'hit' : 'miss', text: hit ? s().hit : s().miss });
        if (test && test.cached) outcome.append(el('span', { class: 'badge', text: s().cached }));
        body.append(el('tr', {},
          el('th', { scope: 'row', text: test && test.object !== undefined ? String(test.object) : '?' }),
          outcome,
          el('td', { text: test && isNumber(test.t) ? num(test.t) : '—' })));
      }
      table.append(body);
      add('fact-tested', s().tested, table);
    } else {
      add('fact-tested', s().tested, el('span', { class: 'muted', text: s().tested_none }));
    }

    // The result once found; before that the nearest hit known so far.
    const found = step.action === 'done' || (step.accepted !== undefined && step.accepted !== null);
    if (found) {
      const parts = [el('strong', { class: 'result-text', text: hitText(trace.result) })];
      const truth = trace.exact_result;
      if (truth && JSON.stringify(truth) !== JSON.stringify(trace.result))
        parts.push(el('span', { class: 'truth', text: `${s().truth}: ${hitText(truth)}` }));
      add('fact-result', s().result, ...parts);
    } else if (step.best && typeof step.best === 'object') {
      add('fact-result', s().result, el('span', { text: `${s().pending}; ${s().best}: ${hitText(step.best)}` }));
    } else {
      add('fact-result', s().result, el('span', { class: 'muted', text: s().pending }));
    }
    return list;
  }

  // Every field of the step as the trace has it: fields that a later version
  // of the trace adds are shown here too.
  function detailsTable(step) {
    const body = el('tbody');
    for (const [key, value] of Object.entries(step || {})) {
      const text = typeof value === 'string' ? value : JSON.stringify(value);
      body.append(el('tr', {}, el('th', { scope: 'row', text: key }), el('td', {}, el('code', { text }))));
    }
    return el('table', { class: 'fields' },
      el('thead', {}, el('tr', {},
        el('th', { scope: 'col', text: s().field }),
        el('th', { scope: 'col', text: s().value }))),
      body);
  }

  // ---- showing a step -----------------------------------------------------
  const stepButtons = [];

  function buildStepList() {
    const list = $('step-list');
    list.replaceChildren();
    stepButtons.length = 0;
    steps.forEach((step, index) => {
      const button = el('button', { type: 'button', class: 'step-link', 'data-step': String(index + 1) },
        el('span', { class: 'num', text: String(index + 1) }),
        el('span', { class: 'text' }, rich(caption(step))));
      button.addEventListener('click', () => { pause(); show(index); });
      stepButtons.push(button);
      list.append(el('li', {}, button));
    });
  }

  function renderPanel() {
    const step = steps[current] || {};
    const action = typeof step.action === 'string' ? (s().actions[step.action] || step.action) : '';
    $('panel-heading').textContent = action ? `${stepHeading(current)} · ${action}` : stepHeading(current);
    $('caption').replaceChildren(rich(caption(step)));
    $('facts').replaceChildren(facts(step));
    $('details-body').replaceChildren(detailsTable(step));
  }

  function setHash() {
    const hash = `#step=${current + 1}`;
    if (location.hash === hash) return;
    try {
      history.replaceState(history.state, '', hash);  // keeps the enlarged picture's entry
    } catch (_) {
      location.replace(hash);
    }
  }

  function show(index, { updateHash = true } = {}) {
    if (!total) return;
    current = Math.max(0, Math.min(total - 1, index));
    figures.forEach((figure, k) => figure.classList.toggle('current', k === current));
    stepButtons.forEach((button, k) => {
      if (k === current) button.setAttribute('aria-current', 'step');
      else button.removeAttribute('aria-current');
    });
    const slider = $('timeline');
    slider.value = String(current + 1);
    slider.setAttribute('aria-valuetext', stepHeading(current));
    $('counter').textContent = `${current + 1} / ${total}`;
    $('first').setAttribute('aria-disabled', String(current === 0));
    $('back').setAttribute('aria-disabled', String(current === 0));
    $('forward').setAttribute('aria-disabled', String(current === total - 1));
    $('last').setAttribute('aria-disabled', String(current === total - 1));
    renderPanel();
    scrollStepIntoList();
    if (updateHash) setHash();
  }

  // Keeps the current entry of the step list visible without scrolling the page.
  function scrollStepIntoList() {
    const list = $('step-list');
    const button = stepButtons[current];
    if (!button || list.scrollHeight <= list.clientHeight) return;
    const item = button.parentElement;
    if (item.offsetTop < list.scrollTop) list.scrollTop = item.offsetTop;
    else if (item.offsetTop + item.offsetHeight > list.scrollTop + list.clientHeight)
      list.scrollTop = item.offsetTop + item.offsetHeight - list.clientHeight;
  }

  // ---- playing --------------------------------------------------------------
  const playing = () => timer !== null;
  function setPlayButton() {
    const button = $('play');
    button.querySelector('.label').textContent = playing() ? s().pause : s().play;
    button.dataset.playing = String(playing());
  }
  function schedule() {
    timer = window.setTimeout(() => {
      if (current >= total - 1) { pause(); return; }
      show(current + 1);
      if (current >= total - 1) pause();
      else schedule();
    }, Number($('speed').value) || 2000);
  }
  function play() {
    if (playing() || total < 2) return;
    if (current >= total - 1) show(0);
    schedule();
    setPlayButton();
  }
  function pause() {
    if (timer !== null) window.clearTimeout(timer);
    timer = null;
    setPlayButton();
  }
  const togglePlay = () => (playing() ? pause() : play());
  // A step chosen by hand while playing: playing goes on from there.
  function step(index) {
    show(index);
    if (playing()) {
      window.clearTimeout(timer);
      if (current >= total - 1) pause();
      else schedule();
    }
  }

  // ---- the enlarged picture (phones) ----------------------------------------
  // Across a phone's screen a slide-shaped frame is drawn at a third of its
  // size. A tap (or a pinch) on it shows it over the whole screen, at the size
  // it was drawn for, to be dragged and pinched; a tap, Escape, the close
  // button or the back gesture closes it. The frames themselves become the
  // full-screen view (CSS), so stepping while enlarged keeps working.
  const narrow = window.matchMedia('screen and (max-width: 640px)');
  const frames = $('frames');
  const zoom = { open: false, width: 0, pointers: new Map(), gesture: null, last: null, leaving: false, focus: null };

  const currentPicture = () => (figures[current] ? figures[current].querySelector(`.frame-svg[data-lang="${lang}"]`) : null);
  const drawnWidth = (svg) => (svg.viewBox && svg.viewBox.baseVal && svg.viewBox.baseVal.width) || 1024;
  const aspect = (svg) => {
    const box = svg.viewBox && svg.viewBox.baseVal;
    return box && box.width ? box.height / box.width : 9 / 16;
  };
  // The picture's widths: the whole picture on the screen, the size it was
  // drawn for (or as much as fits the screen's height), and the largest.
  function zoomWidths(svg) {
    const fit = Math.min(frames.clientWidth, frames.clientHeight / aspect(svg));
    const readable = Math.max(fit, Math.min(drawnWidth(svg), frames.clientHeight / aspect(svg)));
    return { fit, readable, most: 3 * drawnWidth(svg) };
  }
  // The picture's point under (x, y) on the screen, as fractions of its size.
  const pictureAt = (x, y) => {
    const svg = currentPicture();
    if (!svg) return { fx: 0.5, fy: 0.5 };
    const box = svg.getBoundingClientRect();
    return { fx: (x - box.left) / box.width, fy: (y - box.top) / box.height };
  };
  // The picture `width` px wide, its point (fx, fy) at (x, y) on the screen.
  function zoomTo(width, fx, fy, x, y) {
    const svg = currentPicture();
    if (!svg) return;
    const { fit, most } = zoomWidths(svg);
    zoom.width = Math.max(fit, Math.min(most, width));
    frames.style.setProperty('--zoom-width', `${zoom.width}px`);
    const box = svg.getBoundingClientRect();
    frames.scrollLeft += box.left + fx * box.width - x;
    frames.scrollTop += box.top + fy * box.height - y;
  }

  function openZoom({ fx = 0.5, fy = 0.5, x, y, width } = {}) {
    if (zoom.open || !currentPicture()) return;
    zoom.open = true;
    zoom.focus = document.activeElement;
    root.classList.add('zoomed');
    frames.classList.add('zoomed');
    frames.setAttribute('role', 'dialog');
    frames.setAttribute('aria-modal', 'true');
    frames.setAttribute('aria-label', s().zoomed);
    // The back gesture closes the picture instead of leaving the page.
    try { history.pushState({ scenetreeZoom: true }, ''); } catch (_) { /* no entry: back leaves */ }
    zoomTo(width !== undefined ? width : zoomWidths(currentPicture()).readable, fx, fy,
      x !== undefined ? x : frames.clientWidth / 2, y !== undefined ? y : frames.clientHeight / 2);
    $('unzoom').focus({ preventScroll: true });
  }

  function closeZoom({ fromHistory = false } = {}) {
    if (!zoom.open) return;
    zoom.open = false;
    zoom.pointers.clear();
    zoom.gesture = null;
    root.classList.remove('zoomed');
    frames.classList.remove('zoomed');
    ['role', 'aria-modal', 'aria-label'].forEach((name) => frames.removeAttribute(name));
    frames.style.removeProperty('--zoom-width');
    if (!fromHistory && history.state && history.state.scenetreeZoom) {
      zoom.leaving = true;
      history.back();
    }
    const focus = zoom.focus;
    zoom.focus = null;
    if (focus && focus !== document.body && document.contains(focus)) focus.focus({ preventScroll: true });
  }

  const distance = (a, b) => Math.max(1, Math.hypot(a.x - b.x, a.y - b.y));
  const middle = (a, b) => ({ x: (a.x + b.x) / 2, y: (a.y + b.y) / 2 });
  // A drag scrolls by how far the finger is from where it started (adding up
  // each move's rounded scroll would drift).
  const panFrom = (point) => ({ x: point.x, y: point.y, left: frames.scrollLeft, top: frames.scrollTop });

  // One finger drags the enlarged picture, two pinch it; two fingers on the
  // small picture open it and go on pinching.
  frames.addEventListener('pointerdown', (event) => {
    const target = event.target instanceof Element ? event.target : null;
    const onPicture = narrow.matches && event.pointerType === 'touch' && target && target.closest('.frame-svg');
    if (zoom.open ? target && target.closest('#unzoom') : !onPicture) return;
    zoom.pointers.set(event.pointerId, { x: event.clientX, y: event.clientY });
    if (zoom.pointers.size === 1) {
      zoom.gesture = { x: event.clientX, y: event.clientY, moved: false, pinched: false, pinch: null };
      zoom.gesture.pan = panFrom(zoom.gesture);
    } else if (zoom.pointers.size === 2 && zoom.gesture) {
      const [a, b] = zoom.pointers.values();
      const mid = middle(a, b);
      const at = pictureAt(mid.x, mid.y);
      if (!zoom.open) openZoom({ ...at, ...mid, width: currentPicture().getBoundingClientRect().width });
      zoom.gesture.pinched = true;
      zoom.gesture.pinch = { distance: distance(a, b), width: zoom.width, ...at };
    }
    if (!zoom.open) return;
    for (const id of zoom.pointers.keys()) {
      try { frames.setPointerCapture(id); } catch (_) { /* that finger is gone */ }
    }
  });
  frames.addEventListener('pointermove', (event) => {
    const known = zoom.pointers.get(event.pointerId);
    const gesture = zoom.gesture;
    if (!zoom.open || !known || !gesture) return;
    known.x = event.clientX;
    known.y = event.clientY;
    if (Math.hypot(event.clientX - gesture.x, event.clientY - gesture.y) > 8) gesture.moved = true;
    if (zoom.pointers.size >= 2 && gesture.pinch) {
      const [a, b] = zoom.pointers.values();
      const mid = middle(a, b);
      const { pinch } = gesture;
      zoomTo(pinch.width * distance(a, b) / pinch.distance, pinch.fx, pinch.fy, mid.x, mid.y);
    } else if (zoom.pointers.size === 1) {
      const { pan } = gesture;
      frames.scrollLeft = pan.left - (event.clientX - pan.x);
      frames.scrollTop = pan.top - (event.clientY - pan.y);
    }
  });
  const lift = (event) => {
    if (!zoom.pointers.delete(event.pointerId)) return;
    if (zoom.pointers.size === 1 && zoom.gesture) {  // one finger left: it drags
      zoom.gesture.pinch = null;
      zoom.gesture.pan = panFrom(zoom.pointers.values().next().value);
    }
    if (zoom.pointers.size === 0) {
      zoom.last = zoom.gesture;
      zoom.gesture = null;
    }
  };
  window.addEventListener('pointerup', lift);
  window.addEventListener('pointercancel', lift);

  // A tap (a click) opens the picture where it lands, or closes it; a drag
  // or a pinch is no tap.
  frames.addEventListener('click', (event) => {
    const target = event.target instanceof Element ? event.target : null;
    if (!target) return;
    if (zoom.open) {
      const gesture = zoom.last;
      zoom.last = null;
      if (target.closest('#unzoom') || !gesture || !(gesture.moved || gesture.pinched)) closeZoom();
      return;
    }
    zoom.last = null;
    if (!narrow.matches) return;
    if (target.closest('#enlarge')) openZoom();
    else if (target.closest('.frame-svg')) openZoom({ ...pictureAt(event.clientX, event.clientY), x: event.clientX, y: event.clientY });
  });
  window.addEventListener('popstate', () => {
    const ours = zoom.open || zoom.leaving;
    zoom.leaving = false;
    closeZoom({ fromHistory: true });
    // The entry gone back to may name an older step than the one shown.
    if (ours) setHash();
  });
  window.addEventListener('resize', () => {
    if (!zoom.open) return;
    const x = frames.clientWidth / 2;
    const y = frames.clientHeight / 2;
    const at = pictureAt(x, y);
    zoomTo(zoom.width, at.fx, at.fy, x, y);
  });
  // Keys of the enlarged picture; the others (the arrows) go on stepping.
  function zoomKey(event) {
    const by = { '+': 1.25, '=': 1.25, '-': 0.8 }[event.key];
    if (event.key === 'Escape') {
      closeZoom();
    } else if (event.key === 'Tab') {
      $('unzoom').focus();  // the focus stays in the view
    } else if (by) {
      const x = frames.clientWidth / 2;
      const y = frames.clientHeight / 2;
      const at = pictureAt(x, y);
      zoomTo(zoom.width * by, at.fx, at.fy, x, y);
    } else {
      return false;
    }
    return true;
  }

  // ---- language -------------------------------------------------------------
  function translate() {
    document.querySelectorAll('[data-i18n]').forEach((node) => {
      // Phones: short words where the long ones do not fit.
      const key = narrow.matches && node.dataset.i18nShort ? node.dataset.i18nShort : node.dataset.i18n;
      const text = s()[key];
      if (typeof text === 'string') node.textContent = text;
    });
  }
  narrow.addEventListener('change', translate);

  function applyLanguage(next, { store = false } = {}) {
    lang = LANGS.includes(next) ? next : 'en';
    root.lang = lang;
    if (store) {
      try { window.localStorage.setItem(STORAGE_KEY, lang); } catch (_) { /* not kept */ }
    }
    translate();
    document.querySelectorAll('[data-i18n-label]').forEach((node) => {
      const text = s()[node.dataset.i18nLabel];
      if (typeof text === 'string') node.setAttribute('aria-label', text);
    });
    document.querySelectorAll('[data-set-lang]').forEach((button) => {
      button.setAttribute('aria-pressed', String(button.dataset.setLang === lang));
    });
    const meta = [];
    if (trace.structure) meta.push(s().structures[trace.structure] || trace.structure);
    if (trace.mode) meta.push(s().modes[trace.mode] || trace.mode);
    if (trace.mailbox) meta.push(s().mailbox);
    meta.push(s().steps_count(total));
    $('meta').textContent = meta.join(' · ');
    // The handout (print view): each frame's state as text.
    figures.forEach((figure, k) => {
      const box = figure.querySelector('.facts');
      if (box && steps[k]) box.replaceChildren(facts(steps[k]));
    });
    buildStepList();
    setPlayButton();
    show(current, { updateHash: false });
  }

  // ---- wiring ---------------------------------------------------------------
  const guarded = (button, action) => {
    $(button).addEventListener('click', () => {
      if ($(button).getAttribute('aria-disabled') === 'true') return;
      action();
    });
  };
  guarded('first', () => step(0));
  guarded('back', () => step(current - 1));
  guarded('forward', () => step(current + 1));
  guarded('last', () => step(total - 1));
  $('play').addEventListener('click', togglePlay);
  $('speed').addEventListener('change', () => {
    if (playing()) { window.clearTimeout(timer); schedule(); }
  });
  $('timeline').addEventListener('input', (event) => step(Number(event.target.value) - 1));
  document.querySelectorAll('[data-set-lang]').forEach((button) => {
    button.addEventListener('click', () => applyLanguage(button.dataset.setLang, { store: true }));
  });

  document.addEventListener('keydown', (event) => {
    if (event.defaultPrevented || event.altKey || event.ctrlKey || event.metaKey) return;
    if (zoom.open && zoomKey(event)) {
      event.preventDefault();
      return;
    }
    const target = event.target instanceof Element ? event.target : null;
    // Form fields keep their own keys (the slider moves by arrows itself).
    if (target && target.closest('input, select, textarea, [contenteditable="true"]')) return;
    const onButton = target && target.closest('button, summary, a[href]');
    switch (event.key) {
      case 'ArrowLeft': step(current - 1); break;
      case 'ArrowRight': step(current + 1); break;
      case 'Home': step(0); break;
      case 'End': step(total - 1); break;
      case ' ':
      case 'Spacebar':
        if (onButton) return;  // space presses the focused button
        togglePlay();
        break;
      default: return;
    }
    event.preventDefault();
  });

  // #step=N (1-based, as the frames' "Step N / total" and the PDF's pages).
  const stepFromHash = () => {
    const match = /^#step=(\d+)$/.exec(location.hash);
    return match ? Number(match[1]) - 1 : null;
  };
  // Closing the enlarged picture goes back to an entry whose step popstate
  // has already set right: that is no jump.
  window.addEventListener('hashchange', () => {
    const index = stepFromHash();
    if (index !== null && index !== current) { pause(); show(index, { updateHash: false }); }
  });

  if (!total) {
    $('caption').textContent = STRINGS[lang].no_trace;
  }
  const slider = $('timeline');
  slider.max = String(Math.max(1, total));
  const initial = stepFromHash();
  current = initial === null ? 0 : Math.max(0, Math.min(total - 1, initial));
  applyLanguage(lang);
  if (initial !== null && total) setHash();
  root.classList.add('js');
})();
