// The playground page: input and painting only. Every algorithm, caption and
// drawing decision is made by the C++ library compiled to WebAssembly (the
// session in session.cpp, called with JSON requests); this script turns the
// pointer and the controls into requests and paints the display lists
// (scenetree/display-list@1, docs/formats.md) that come back into SVG.
(() => {
  'use strict';
  const SVG = 'http://www.w3.org/2000/svg';
  const XHTML = 'http://www.w3.org/1999/xhtml';
  const $ = (id) => document.getElementById(id);

  const STRINGS = {
    en: { structure: 'Structure', split: 'Cut rule', method: 'Build', volume: 'Volume', cells: 'Cells',
      max_depth: 'Max depth', max_objects: 'Max objects', mode: 'Mode', lecture: 'lecture', exact: 'exact',
      language: 'Language', snap: 'snap to grid', point_mode: 'point query', first: 'First', back: 'Back',
      play: 'Play', pause: 'Pause', forward: 'Forward', last: 'Last', exercise_tree: "the exercise's tree",
      hint: "Drag the ray's origin, its direction handle or a body; click a body to resize or delete it; every change rebuilds the structure and casts the ray again. Keys: ← → step, Home / End first / last, space play / pause, Delete, Ctrl+Z / Ctrl+Shift+Z undo / redo. Drop a scene or exercise file onto the page to open it.",
      add_rect: '+ rectangle', add_circle: '+ circle', add_polygon: '+ polygon', delete: 'Delete', undo: 'Undo', redo: 'Redo',
      open: 'Open a file…', corner: 'corner', radius: 'radius', vertex: 'vertex', node: 'node',
      not_json: 'is not a JSON file',
      needs_file: (file, key, path, base) => `${file} reads its ${key} from ${path}: drop or open ${base} together with it.`, click_nodes: 'Or click the nodes of the tree in the order you take them: each click writes its line.',
      point_hint: 'Click a point: the point query.', origin: "the ray's origin", direction: "the ray's direction",
      body: 'body', dl_scene: 'scene.json', dl_tree: 'tree.json', dl_trace: 'trace.json', dl_svg: 'frame.svg',
      check_title: 'Check my simulation', check_button: 'Check', points: 'points',
      check_hint: 'Write the steps in the text notation (docs/notation.md), one line a step; the grader of `scenetree grade` marks them against the exercise as given.',
      broken_link: "The link's state cannot be read; the page's own scene is shown." },
    cs: { structure: 'Struktura', split: 'Pravidlo řezu', method: 'Stavba', volume: 'Obálka', cells: 'Buňky',
      max_depth: 'Max. hloubka', max_objects: 'Max. těles', mode: 'Režim', lecture: 'podle přednášky', exact: 'přesný',
      language: 'Jazyk', snap: 'přichytit k mřížce', point_mode: 'dotaz na bod', first: 'První', back: 'Zpět',
      play: 'Přehrát', pause: 'Pozastavit', forward: 'Vpřed', last: 'Poslední', exercise_tree: 'strom úlohy',
      hint: 'Táhněte počátek paprsku, úchyt jeho směru nebo těleso; kliknutím na těleso ho vyberete ke změně velikosti nebo smazání; každá změna znovu postaví strukturu a vrhne paprsek. Klávesy: ← → krok, Home / End první / poslední, mezerník přehrát / pozastavit, Delete smazat, Ctrl+Z / Ctrl+Shift+Z zpět / znovu. Soubor scény nebo úlohy otevřete přetažením na stránku.',
      add_rect: '+ obdélník', add_circle: '+ kruh', add_polygon: '+ mnohoúhelník', delete: 'Smazat', undo: 'Zpět', redo: 'Znovu',
      open: 'Otevřít soubor…', corner: 'roh', radius: 'poloměr', vertex: 'vrchol', node: 'uzel',
      not_json: 'není soubor JSON',
      needs_file: (file, key, path, base) => `${file} čte ${key === 'scene' ? 'scénu' : 'strom'} ze souboru ${path}: přetáhněte nebo otevřete ${base} spolu s ním.`, click_nodes: 'Nebo klikejte na uzly stromu v pořadí, v jakém je berete: každé kliknutí zapíše svůj řádek.',
      point_hint: 'Klikněte na bod: dotaz na bod.', origin: 'počátek paprsku', direction: 'směr paprsku',
      body: 'těleso', dl_scene: 'scene.json', dl_tree: 'tree.json', dl_trace: 'trace.json', dl_svg: 'frame.svg',
      check_title: 'Zkontrolovat moji simulaci', check_button: 'Zkontrolovat', points: 'bodů',
      check_hint: 'Zapište kroky v textovém zápisu (docs/cs/notation.md), jeden řádek na krok; opravovač příkazu `scenetree grade` je obodová podle zadání úlohy.',
      broken_link: 'Stav v odkazu nelze přečíst; ukazuje se vlastní scéna stránky.' },
  };

  let core = null;          // the WebAssembly module
  let state = null;         // {scene, structure, options, ray, trace}: the session's answer
  let exercise = null;      // {id, kind, title, has_tree} for an exercise
  let current = 0;          // the step shown, 0-based
  let frame = null;         // the last frame: {display_list, view, step}
  let pointAnswer = null;   // the point query's answer in point mode
  let playing = null;
  let lastGrade = null;     // the grader's last answer: {grade, feedback, figure}
  // Once the scene, structure, options or ray differ from the page's own
  // document, the URL's fragment holds them (`#step=N&state=...`), so that
  // a link reproduces what is shown.
  let edited = false;
  let encoded = null;       // the state's text in the fragment, made once per change
  let selected = null;      // the id of the body selected for resizing or deleting
  // The documents before each change ({scene, structure, options, ray}),
  // for undo, and those undone, for redo.
  const undoStack = [];
  const redoStack = [];
  let treeLabels = [];      // the shown tree diagram's node labels: {markup, box} in page units

  const request = (body) => {
    const answer = JSON.parse(core.ccall('scenetree_request', 'string', ['string'], [JSON.stringify(body)]));
    $('status').textContent = answer.error ? answer.error : '';
    if (!answer.error && body.op === 'update') edited = true;
    return answer.error ? null : answer;
  };

  // The state in the fragment: its JSON (the project's formats) as base64url
  // of its UTF-8 bytes.
  function encodeState() {
    const { scene, structure, options, ray } = state;
    const bytes = new TextEncoder().encode(JSON.stringify({ scene, structure, options, ray }));
    let binary = '';
    for (let i = 0; i < bytes.length; i += 0x8000) binary += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
    return btoa(binary).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
  }
  function decodeState(text) {
    const b64 = text.replace(/-/g, '+').replace(/_/g, '/');
    const binary = atob(b64 + '='.repeat((4 - (b64.length % 4)) % 4));
    return JSON.parse(new TextDecoder().decode(Uint8Array.from(binary, (c) => c.charCodeAt(0))));
  }
  // `#step=N`, `#step=N&state=...`: the step (from 1) and the state, if any.
  function readFragment() {
    const params = new URLSearchParams(location.hash.slice(1));
    const step = /^\d+$/.test(params.get('step') ?? '') ? Number(params.get('step')) : null;
    let saved = null;
    let broken = false;
    try {
      if (params.get('state')) saved = decodeState(params.get('state'));
    } catch {
      broken = true;
    }
    return { step, saved, broken };
  }
  const strings = () => STRINGS[state?.options.language === 'cs' ? 'cs' : 'en'];
  const narrow = () => window.matchMedia('(max-width: 700px)').matches;
  // A tall frame on a phone: the session lays it out in portrait.
  const frameSize = () => (narrow() ? { width: 640, height: 1040 } : { width: 1024, height: 576 });

  // --- painting a display list into SVG --------------------------------------

  const multiply = (a, b) => [a[0] * b[0] + a[2] * b[1], a[1] * b[0] + a[3] * b[1],
    a[0] * b[2] + a[2] * b[3], a[1] * b[2] + a[3] * b[3],
    a[0] * b[4] + a[2] * b[5] + a[4], a[1] * b[4] + a[3] * b[5] + a[5]];
  const apply = (m, x, y) => [m[0] * x + m[2] * y + m[4], m[1] * x + m[3] * y + m[5]];
  const num = (v) => (Math.round(v * 1000) / 1000).toString();
  const rgba = (c) => `rgba(${Math.round(c[0] * 255)},${Math.round(c[1] * 255)},${Math.round(c[2] * 255)},${c[3]})`;

  // Text for markup and attributes: the labels come from the scene's file.
  const escapeText = (text) => text.replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]);

  // Pango markup (<b>, <i>, <sub>, <sup>, <span>, entities) as SVG tspans or
  // HTML spans, as markup text.
  function markupText(markup, html) {
    // Most labels are plain text: no parser for them (a frame has thousands).
    if (!/[<&]/.test(markup)) return escapeText(markup);
    const doc = new DOMParser().parseFromString(`<m>${markup}</m>`, 'application/xml');
    if (doc.querySelector('parsererror')) return escapeText(markup.replace(/<[^>]*>/g, ''));
    const tag = html ? 'span' : 'tspan';
    const convert = (node) => {
      if (node.nodeType === 3) return escapeText(node.nodeValue);
      if (node.nodeType !== 1) return '';
      const name = node.nodeName;
      const style = [];
      let shift = '';
      if (name === 'b') style.push('font-weight:bold');
      if (name === 'i') style.push('font-style:italic');
      if (name === 'sub' || name === 'sup') {
        style.push('font-size:70%');
        if (html) style.push(`vertical-align:${name}`);
        else shift = ` baseline-shift="${name === 'sub' ? 'sub' : 'super'}"`;
      }
      if (name === 'span') {
        const colour = node.getAttribute('foreground') || node.getAttribute('color') || node.getAttribute('fgcolor');
        if (colour) style.push(html ? `color:${colour}` : `fill:${colour}`);
        const weight = node.getAttribute('weight') || node.getAttribute('font_weight');
        if (weight) style.push(`font-weight:${weight === 'heavy' || weight === 'ultrabold' ? 'bold' : weight}`);
        const fontStyle = node.getAttribute('style') || node.getAttribute('font_style');
        if (fontStyle) style.push(`font-style:${fontStyle}`);
        const size = node.getAttribute('size') || node.getAttribute('font_size');
        if (size === 'smaller' || size === 'small') style.push('font-size:85%');
        if (size === 'larger' || size === 'large') style.push('font-size:115%');
      }
      const styled = style.length ? ` style="${escapeText(style.join(';'))}"` : '';
      return `<${tag}${styled}${shift}>${[...node.childNodes].map(convert).join('')}</${tag}>`;
    };
    return [...doc.documentElement.childNodes].map(convert).join('');
  }

  // Cairo's model: a current path (kept in page coordinates, transformed as
  // it is made), a state stack; each fill or stroke an SVG path, each clip a
  // clipPath inside the one before. The SVG is written as markup and parsed
  // once by the browser: a frame of 1,000 bodies has some 10,000 elements.
  // `labelsOut`, if given, receives the tree diagram's one-line labels with
  // their page boxes.
  function svgMarkup(list, pageIndex = 0, labelsOut = null) {
    const defs = [];
    const body = [];
    let clipCount = 0;
    let s = { color: [0, 0, 0, 1], width: 2, dash: [], offset: 0, cap: 'round', join: 'round', m: [1, 0, 0, 1, 0, 0], clip: null };
    const stack = [];
    const groupNames = [];
    let d = '';
    let hasPoint = false;  // Cairo's current point: an arc joins it by a line
    let cx = 0;
    let cy = 0;
    const clipped = () => (s.clip ? ` clip-path="url(#${s.clip})"` : '');
    const moveTo = (x, y) => { [cx, cy] = apply(s.m, x, y); d += `M${num(cx)} ${num(cy)}`; hasPoint = true; };
    const lineTo = (x, y) => { [cx, cy] = apply(s.m, x, y); d += `L${num(cx)} ${num(cy)}`; };
    const arc = (x, y, r, a0, a1) => {
      // Béziers of at most a quarter turn each, then the transform: exact for any affine map.
      const start = [x + r * Math.cos(a0), y + r * Math.sin(a0)];
      if (hasPoint) lineTo(...start); else moveTo(...start);
      const turns = Math.max(1, Math.ceil(Math.abs(a1 - a0) / (Math.PI / 2)));
      const step = (a1 - a0) / turns;
      const k = (4 / 3) * Math.tan(step / 4);
      for (let i = 0; i < turns; i++) {
        const t0 = a0 + i * step;
        const t1 = t0 + step;
        const p1 = apply(s.m, x + r * (Math.cos(t0) - k * Math.sin(t0)), y + r * (Math.sin(t0) + k * Math.cos(t0)));
        const p2 = apply(s.m, x + r * (Math.cos(t1) + k * Math.sin(t1)), y + r * (Math.sin(t1) - k * Math.cos(t1)));
        [cx, cy] = apply(s.m, x + r * Math.cos(t1), y + r * Math.sin(t1));
        d += `C${num(p1[0])} ${num(p1[1])} ${num(p2[0])} ${num(p2[1])} ${num(cx)} ${num(cy)}`;
      }
    };
    const scaleOf = () => Math.sqrt(Math.abs(s.m[0] * s.m[3] - s.m[1] * s.m[2]));
    // A fill that keeps its path, then the stroke of that same path (Cairo's
    // way to draw a body or a node) is one SVG element: SVG fills it, then
    // strokes it, as Cairo did. Half the elements for the browser to style.
    let preservedFill = null;  // {index in body, d, clip} of such a fill
    const paintPath = (kind, preserve) => {
      let attributes;
      if (kind === 'fill') {
        body.push(`<path d="${d || 'M0 0'}" fill="${rgba(s.color)}"${clipped()}/>`);
        preservedFill = preserve ? { index: body.length - 1, d, clip: s.clip } : null;
        return;
      } else {
        // Round caps and joins are the root's: most strokes say nothing more.
        attributes = `stroke="${rgba(s.color)}" stroke-width="${num(s.width * scaleOf())}"`;
        if (s.cap !== 'round') attributes += ` stroke-linecap="${s.cap}"`;
        if (s.join !== 'round') attributes += ` stroke-linejoin="${s.join}"`;
        if (s.dash.length) {
          attributes += ` stroke-dasharray="${s.dash.map((v) => num(v * scaleOf())).join(' ')}"`;
          if (s.offset) attributes += ` stroke-dashoffset="${num(s.offset * scaleOf())}"`;
        }
      }
      const fill = preservedFill;
      preservedFill = null;
      if (fill && fill.d === d && fill.clip === s.clip && fill.index === body.length - 1) {
        body[fill.index] = `${body[fill.index].slice(0, -2)} ${attributes}/>`;
        return;
      }
      body.push(`<path d="${d || 'M0 0'}" fill="none" ${attributes}${clipped()}/>`);
    };
    const text = (op) => {
      const [x, y, w, h] = op.box;
      const size = op.size;
      const color = rgba(op.rgba);
      const matrix = s.m.map(num).join(' ');
      if (op.wrap) {
        // Wrapped text: the browser wraps it in the box the measurer gave.
        const style = `font-size:${size}px;line-height:1.164;color:${color};` +
          `text-align:${op.align || 'left'};${op.bold ? 'font-weight:bold;' : ''}${op.italic ? 'font-style:italic;' : ''}` +
          'white-space:pre-wrap;overflow-wrap:break-word;font-family:inherit';
        body.push(`<foreignObject x="${num(x)}" y="${num(y)}" width="${num(w)}" height="${num(h + size)}" ` +
          `transform="matrix(${matrix})"${clipped()}><div xmlns="${XHTML}" style="${style}">` +
          `${markupText(op.markup, true)}</div></foreignObject>`);
        return;
      }
      // Spaces kept (the root's white-space: pre); most labels are drawn untransformed.
      const identity = s.m[0] === 1 && s.m[1] === 0 && s.m[2] === 0 && s.m[3] === 1 && s.m[4] === 0 && s.m[5] === 0;
      let attributes = `${identity ? '' : `transform="matrix(${matrix})" `}font-size="${num(size)}" fill="${color}"`;
      if (op.bold) attributes += ' font-weight="bold"';
      if (op.italic) attributes += ' font-style="italic"';
      if (op.halo)
        attributes += ` paint-order="stroke" stroke="rgba(255,255,255,0.9)" stroke-width="${num(Math.max(2, 0.28 * size))}" stroke-linejoin="round"`;
      const lines = op.markup.split('\n');
      const lineHeight = lines.length > 0 ? h / lines.length : h;
      if (labelsOut && groupNames.includes('tree') && lines.length === 1) {
        // Where the label lies on the page (its box through the transform), for clicking it.
        const corners = [[x, y], [x + w, y], [x, y + h], [x + w, y + h]].map(([px, py]) => apply(s.m, px, py));
        const xs = corners.map((c) => c[0]);
        const ys = corners.map((c) => c[1]);
        labelsOut.push({ markup: op.markup, box: [Math.min(...xs), Math.min(...ys), Math.max(...xs), Math.max(...ys)] });
      }
      // The baseline: DejaVu Sans' ascent in a line of 1.164 × its size.
      if (lines.length === 1) {
        // One line: the text element itself at the baseline, no tspan.
        body.push(`<text x="${num(x)}" y="${num(y + lineHeight * 0.8)}" ${attributes}${clipped()}>${markupText(op.markup, false)}</text>`);
        return;
      }
      const spans = lines.map((line, i) => `<tspan x="${num(x)}" y="${num(y + i * lineHeight + lineHeight * 0.8)}">${markupText(line, false)}</tspan>`);
      body.push(`<text ${attributes}${clipped()}>${spans.join('')}</text>`);
    };
    for (const op of list.pages[pageIndex] || []) {
      switch (op.op) {
        case 'path':
          for (const seg of op.d) {
            const [verb, a, b, c, e, f, g] = seg;
            if (verb === 'M') moveTo(a, b);
            else if (verb === 'L') lineTo(a, b);
            else if (verb === 'C') {
              const p1 = apply(s.m, a, b);
              const p2 = apply(s.m, c, e);
              [cx, cy] = apply(s.m, f, g);
              d += `C${num(p1[0])} ${num(p1[1])} ${num(p2[0])} ${num(p2[1])} ${num(cx)} ${num(cy)}`;
            } else if (verb === 'A') arc(a, b, c, e, f);
            else if (verb === 'R') { moveTo(a, b); lineTo(a + c, b); lineTo(a + c, b + e); lineTo(a, b + e); d += 'Z'; moveTo(a, b); }
            else if (verb === 'Z') d += 'Z';
            else if (verb === 'N') hasPoint = false;
          }
          break;
        case 'color': s.color = op.rgba; break;
        case 'line_width': s.width = op.width; break;
        case 'dash': s.dash = op.dashes; s.offset = op.offset || 0; break;
        case 'line_cap': s.cap = op.cap; break;
        case 'line_join': s.join = op.join; break;
        case 'translate': s.m = multiply(s.m, [1, 0, 0, 1, op.by[0], op.by[1]]); break;
        case 'scale': s.m = multiply(s.m, [op.by[0], 0, 0, op.by[1], 0, 0]); break;
        case 'rotate': {
          const c = Math.cos(op.radians);
          const n = Math.sin(op.radians);
          s.m = multiply(s.m, [c, n, -n, c, 0, 0]);
          break;
        }
        case 'transform': s.m = multiply(s.m, op.matrix); break;
        case 'save': stack.push({ ...s, dash: [...s.dash] }); break;
        case 'restore': if (stack.length) s = stack.pop(); break;
        case 'fill': paintPath('fill', op.preserve); if (!op.preserve) { d = ''; hasPoint = false; } break;
        case 'stroke': paintPath('stroke', op.preserve); if (!op.preserve) { d = ''; hasPoint = false; } break;
        case 'clip': {
          const id = `clip-${++clipCount}`;
          defs.push(`<clipPath id="${id}"${clipped()}><path d="${d || 'M0 0'}"/></clipPath>`);
          s.clip = id;
          d = '';
          hasPoint = false;
          break;
        }
        case 'text': text(op); break;
        case 'group':
          body.push(`<g data-group="${escapeText(op.id)}">`);
          groupNames.push(op.id);
          break;
        case 'end_group':
          if (groupNames.length > 0) { body.push('</g>'); groupNames.pop(); }
          break;
        default: break;
      }
    }
    body.push('</g>'.repeat(groupNames.length));
    return `<svg xmlns="${SVG}" viewBox="0 0 ${list.width} ${list.height}" width="${list.width}" height="${list.height}" ` +
      `font-family="${escapeText(`${list.font}, Verdana, sans-serif`)}" stroke-linecap="round" stroke-linejoin="round" ` +
      `xml:space="preserve" style="white-space:pre"><defs>${defs.join('')}</defs>${body.join('')}</svg>`;
  }

  // The frame as an SVG element, parsed from its markup at once.
  function paint(list, pageIndex = 0, labelsOut = null) {
    const holder = document.createElement('div');
    holder.innerHTML = svgMarkup(list, pageIndex, labelsOut);
    return holder.firstElementChild;
  }

  // --- handles over the frame --------------------------------------------------

  const toPage = (view, x, y) => [view.left + (x - view.world[0]) * view.scale, view.top + (view.world[3] - y) * view.scale];
  const toWorld = (view, px, py) => [view.world[0] + (px - view.left) / view.scale, view.world[3] - (py - view.top) / view.scale];

  // A body's outline in page units, as SVG markup with `attributes`.
  function shapeMarkup(object, view, attributes) {
    if (object.rect) {
      const [x0, y0, x1, y1] = object.rect;
      const [px, py] = toPage(view, x0, y1);
      return `<rect x="${num(px)}" y="${num(py)}" width="${num((x1 - x0) * view.scale)}" height="${num((y1 - y0) * view.scale)}" ${attributes}/>`;
    }
    if (object.circle) {
      const [px, py] = toPage(view, ...object.circle.center);
      return `<circle cx="${num(px)}" cy="${num(py)}" r="${num(object.circle.radius * view.scale)}" ${attributes}/>`;
    }
    const points = (object.polygon || object.segment || []).map((p) => toPage(view, p[0], p[1]).map(num).join(',')).join(' ');
    return `<${object.polygon ? 'polygon' : 'polyline'} points="${points}" ${attributes}/>`;
  }

  // The handles that resize the selected body: a rectangle's corners, a
  // circle's radius, a polygon's or segment's vertices (world points).
  function resizePoints(object) {
    if (object.rect) {
      const [x0, y0, x1, y1] = object.rect;
      return [[x0, y0], [x1, y0], [x1, y1], [x0, y1]].map((p, i) => ({ handle: 'corner', index: i, at: p }));
    }
    if (object.circle) {
      const { center, radius } = object.circle;
      return [{ handle: 'radius', index: 0, at: [center[0] + radius, center[1]] }];
    }
    return (object.polygon || object.segment || []).map((p, i) => ({ handle: 'vertex', index: i, at: p }));
  }

  // Every node label the tree has (the lecture's labels), to make the
  // diagram's labels clickable.
  function nodeLabels(node, out = new Set()) {
    if (!node) return out;
    if (node.label) out.add(node.label);
    for (const child of node.children || []) nodeLabels(child, out);
    return out;
  }

  // The layer over the frame: the bodies (drag), the selected body's
  // outline and resize handles, the tree's nodes (click to write a line of
  // the simulation) and the ray's two handles. Markup, parsed with the frame.
  function handlesMarkup(view) {
    const t = strings();
    const parts = ['<g data-group="handles">'];
    for (const object of state.scene.objects) {
      // Invisible, as playground.css says of every [data-object]; a segment is grabbed by a wide stroke.
      const thin = object.segment ? ' style="fill:none;stroke-width:12px"' : '';
      parts.push(shapeMarkup(object, view, `data-object="${escapeText(object.id)}"${thin} aria-label="${escapeText(`${t.body} ${object.id}`)}"`));
    }
    const chosen = selected && state.scene.objects.find((o) => o.id === selected);
    if (chosen) {
      parts.push(shapeMarkup(chosen, view, 'fill="none" stroke="#e69f00" stroke-width="2" stroke-dasharray="6 4" pointer-events="none" data-selected="true"'));
      for (const { handle, index, at } of resizePoints(chosen)) {
        const [x, y] = toPage(view, at[0], at[1]);
        parts.push(`<rect x="${num(x - 6)}" y="${num(y - 6)}" width="12" height="12" fill="#fff" stroke="#e69f00" stroke-width="2" ` +
          `data-handle="${handle}" data-index="${index}" aria-label="${escapeText(`${t[handle]} ${index + 1}, ${t.body} ${chosen.id}`)}"/>`);
      }
    }
    if (!$('check').hidden && treeLabels.length) {
      const labels = nodeLabels(state.trace.tree?.root);
      for (const { markup, box } of treeLabels) {
        if (!labels.has(markup)) continue;
        const [x0, y0, x1, y1] = box;
        parts.push(`<rect x="${num(x0 - 4)}" y="${num(y0 - 3)}" width="${num(x1 - x0 + 8)}" height="${num(y1 - y0 + 6)}" rx="4" ` +
          `fill="transparent" stroke="transparent" stroke-width="2" data-node="${escapeText(markup)}" aria-label="${escapeText(`${t.node} ${markup}`)}"/>`);
      }
    }
    const ray = state.ray;
    const [ox, oy] = toPage(view, ...ray.origin);
    const [dx, dy] = toPage(view, ray.origin[0] + ray.direction[0], ray.origin[1] + ray.direction[1]);
    const handle = (name, x, y, label) => parts.push(`<circle cx="${num(x)}" cy="${num(y)}" r="9" ` +
      `fill="${name === 'ray-origin' ? 'rgba(213,94,0,0.35)' : 'rgba(255,255,255,0.6)'}" stroke="#d55e00" stroke-width="2" ` +
      `data-handle="${name}" aria-label="${escapeText(label)}"/>`);
    handle('ray-direction', dx, dy, t.direction);
    handle('ray-origin', ox, oy, t.origin);
    parts.push('</g>');
    return parts.join('');
  }

  // --- drawing the current step -------------------------------------------------

  function draw() {
    if (!state) return;
    const size = frameSize();
    let answer;
    if ($('point-mode').checked && pointAnswer) answer = pointAnswer;
    else answer = request({ op: 'frame', step: current, ...size });
    if (!answer) return;
    frame = answer;
    treeLabels = [];
    let markup = svgMarkup(answer.display_list, 0, treeLabels);
    if (answer.view && !$('point-mode').checked) markup = markup.replace(/<\/svg>$/, `${handlesMarkup(answer.view)}</svg>`);
    $('frame').innerHTML = markup;
    updateEditButtons();
    const total = state.trace.steps.length;
    $('timeline').max = String(total);
    $('timeline').value = String(current + 1);
    $('counter').textContent = `${current + 1} / ${total}`;
    writeFragment();
  }

  // The address follows once the changes pause: each write costs the
  // browser 5 ms or more (60 ms for the long address of 1,000 bodies), more
  // than a whole change of the lecture's scene may take while a drag goes on.
  let fragmentTimer = null;
  function writeFragment() {
    clearTimeout(fragmentTimer);
    fragmentTimer = setTimeout(() => {
      fragmentTimer = null;
      if (edited && encoded === null) encoded = encodeState();
      const hash = `#step=${current + 1}` + (edited ? `&state=${encoded}` : '');
      if (location.hash !== hash) history.replaceState(null, '', hash);
    }, 150);
  }

  function apply_answer(answer) {
    if (!answer) return false;
    state = { scene: answer.scene, structure: answer.structure, options: answer.options, ray: answer.ray, trace: answer.trace };
    encoded = null;
    current = Math.min(current, state.trace.steps.length - 1);
    if ($('point-mode').checked && pointAnswer) pointAnswer = null;
    return true;
  }

  function update(partial) {
    if (!apply_answer(request({ op: 'update', ...partial }))) return false;
    // The controls show the settings: a drag leaves them as they are.
    if ('structure' in partial || 'options' in partial) showSettings();
    draw();
    return true;
  }

  // --- editing: undo, redo, adding and deleting bodies -------------------------

  const kHistory = 200;  // changes kept for undo
  const snapshot = () => ({ scene: state.scene, structure: state.structure, options: state.options, ray: state.ray });
  const sameDocument = (a, b) => JSON.stringify(a) === JSON.stringify(b);
  function remember(before) {
    undoStack.push(before);
    if (undoStack.length > kHistory) undoStack.shift();
    redoStack.length = 0;
  }
  // A change the user makes: undone by one Undo.
  function change(partial) {
    const before = snapshot();
    if (update(partial) && !sameDocument(before, snapshot())) remember(before);
    updateEditButtons();
  }
  // Undo and redo: the document on top of `from` is shown, and the one
  // shown until then goes onto `to`.
  function travel(from, to) {
    if (!from.length) return;
    const now = snapshot();
    // A snapshot names the structure and options: update shows them in the controls.
    if (update(from[from.length - 1])) {
      from.pop();
      to.push(now);
      updateEditButtons();
    }
  }
  const undo = () => travel(undoStack, redoStack);
  const redo = () => travel(redoStack, undoStack);
  function updateEditButtons() {
    $('delete').disabled = !(selected && state.scene.objects.some((o) => o.id === selected));
    $('undo').disabled = undoStack.length === 0;
    $('redo').disabled = redoStack.length === 0;
  }

  // A new body's id: the first free letter, then A1, B1, ...
  function freeId() {
    const used = new Set(state.scene.objects.map((o) => o.id));
    for (let round = 0; ; round++) {
      for (let c = 0; c < 26; c++) {
        const id = String.fromCharCode(65 + c) + (round ? String(round) : '');
        if (!used.has(id)) return id;
      }
    }
  }
  // Coordinates people read: on the snap grid, or rounded to about a
  // thousandth of the scene (0.01 in the lecture's 16 x 10).
  function tidy(v) {
    if ($('snap').checked) return snap(v);
    const w = state.scene.bounds || frame.view.world;
    const size = Math.max(w[2] - w[0], w[3] - w[1]);
    const unit = 10 ** (Math.floor(Math.log10(size > 0 ? size : 1)) - 3);
    return readable(Math.round(v / unit) * unit);
  }
  // A body's bounding box, [x0, y0, x1, y1].
  function boxOf(object) {
    if (object.rect) return object.rect;
    if (object.circle) {
      const { center: [x, y], radius: r } = object.circle;
      return [x - r, y - r, x + r, y + r];
    }
    const points = object.polygon || object.segment || [];
    const xs = points.map((p) => p[0]);
    const ys = points.map((p) => p[1]);
    return [Math.min(...xs), Math.min(...ys), Math.max(...xs), Math.max(...ys)];
  }

  // A rectangle, circle or triangle an eighth of the scene's size, where it
  // covers the least of the other bodies (the middle first).
  function addBody(kind) {
    const [x0, y0, x1, y1] = state.scene.bounds || frame.view.world;
    const size = Math.min(x1 - x0, y1 - y0) / 8;
    const half = size / 2;
    const covered = (x, y) => state.scene.objects.reduce((sum, o) => {
      const [a0, b0, a1, b1] = boxOf(o);
      const w = Math.min(a1, x + half) - Math.max(a0, x - half);
      const h = Math.min(b1, y + half) - Math.max(b0, y - half);
      return sum + (w > 0 && h > 0 ? w * h : 0);
    }, 0);
    let best = null;
    for (const [fx, fy] of [[0.5, 0.5], ...[0.15, 0.325, 0.5, 0.675, 0.85].flatMap((a) => [0.15, 0.325, 0.5, 0.675, 0.85].map((b) => [a, b]))]) {
      const x = x0 + fx * (x1 - x0);
      const y = y0 + fy * (y1 - y0);
      const c = covered(x, y);
      if (!best || c < best.c) best = { x, y, c };
      if (c === 0) break;
    }
    const [cx, cy] = [tidy(best.x), tidy(best.y)];
    const id = freeId();
    const body = kind === 'rect' ? { id, rect: [tidy(cx - half), tidy(cy - half * 0.7), tidy(cx + half), tidy(cy + half * 0.7)] }
      : kind === 'circle' ? { id, circle: { center: [cx, cy], radius: tidy(half) } }
        : { id, polygon: [[tidy(cx - half), tidy(cy - half * 0.7)], [tidy(cx + half), tidy(cy - half * 0.7)], [cx, tidy(cy + half)]] };
    selected = id;
    change({ scene: { ...state.scene, objects: [...state.scene.objects, body] } });
  }
  function deleteSelected() {
    if (!selected || !state.scene.objects.some((o) => o.id === selected)) return;
    const id = selected;
    selected = null;
    change({ scene: { ...state.scene, objects: state.scene.objects.filter((o) => o.id !== id) } });
  }

  // --- the controls ------------------------------------------------------------

  function showSettings() {
    const o = state.options;
    const select = $('structure');
    const own = exercise?.has_tree && o.tree === 'exercise';
    select.value = own ? 'exercise' : state.structure;
    $('split').value = o.split;
    $('method').value = o.method;
    $('volume').value = o.volume;
    $('cells').value = o.cells ? o.cells.join(',') : '';
    $('max_depth').value = o.max_depth ?? '';
    $('max_objects').value = o.max_objects;
    $('mode').value = o.mode;
    $('mailbox').checked = o.mailbox;
    $('language').value = o.language;
    const kind = state.structure;
    for (const label of document.querySelectorAll('#settings [data-for]')) {
      const what = label.dataset.for;
      const shown = own ? false
        : what === 'depth' ? kind !== 'grid'
          : what === 'objects' ? ['kdtree', 'quadtree', 'bvh', 'bsp'].includes(kind)
            : what === kind;
      label.hidden = !shown;
    }
    const t = strings();
    document.documentElement.lang = o.language;
    for (const node of document.querySelectorAll('[data-i18n]')) {
      const text = t[node.dataset.i18n];
      if (text) node.textContent = text;
    }
    const own_option = select.querySelector('option[value=exercise]');
    if (own_option) own_option.textContent = `${exercise.id}: ${t.exercise_tree}`;
    $('play').textContent = playing ? t.pause : t.play;
    if ($('point-mode').checked) $('hint').textContent = t.point_hint;
  }

  function readSettings(changed) {
    const value = $('structure').value;
    const partial = { options: {} };
    if (changed === 'structure') {
      if (value === 'exercise') {
        partial.structure = exercise.kind.split('-')[0];
        partial.options.tree = 'exercise';
      } else {
        partial.structure = value;
        partial.options.tree = 'build';
      }
    }
    const o = partial.options;
    if (changed === 'split') o.split = $('split').value;
    if (changed === 'method') o.method = $('method').value;
    if (changed === 'volume') o.volume = $('volume').value;
    if (changed === 'cells') {
      const m = /^\s*(\d+)\s*[,x×]\s*(\d+)\s*$/.exec($('cells').value);
      o.cells = m ? [Number(m[1]), Number(m[2])] : null;
    }
    if (changed === 'max_depth') o.max_depth = $('max_depth').value === '' ? null : Number($('max_depth').value);
    if (changed === 'max_objects') o.max_objects = Number($('max_objects').value);
    if (changed === 'mode') o.mode = $('mode').value;
    if (changed === 'mailbox') o.mailbox = $('mailbox').checked;
    if (changed === 'language') o.language = $('language').value;
    change(partial);
  }

  function go(step) {
    if (!state) return;
    const total = state.trace.steps.length;
    current = Math.max(0, Math.min(total - 1, step));
    draw();
  }

  function togglePlay() {
    if (playing) {
      clearInterval(playing);
      playing = null;
    } else {
      if (current >= state.trace.steps.length - 1) go(0);
      playing = setInterval(() => {
        if (current >= state.trace.steps.length - 1) togglePlay();
        else go(current + 1);
      }, 1500);
    }
    $('play').textContent = playing ? strings().pause : strings().play;
  }

  // --- dragging ----------------------------------------------------------------

  // Twelve digits, so that a coordinate reads as people wrote it: a point on
  // the grid is 0.3, not 0.30000000000000004; a shift of 0.5 leaves 7.88.
  const readable = (v) => Number(v.toPrecision(12));

  function snapStep() {
    const w = frame.view.world;
    const size = Math.max(w[2] - w[0], w[3] - w[1]);
    const raw = size / 32;
    const p = 10 ** Math.floor(Math.log10(raw));
    return [1, 2, 5, 10].map((k) => k * p).find((v) => v >= raw) || raw;
  }
  const snap = (v) => {
    if (!$('snap').checked) return v;
    const s = snapStep();
    return readable(Math.round(v / s) * s);
  };

  function moved(object, dx, dy) {
    const out = { ...object };
    const shift = (p) => [readable(p[0] + dx), readable(p[1] + dy)];
    if (object.rect) out.rect = [readable(object.rect[0] + dx), readable(object.rect[1] + dy), readable(object.rect[2] + dx), readable(object.rect[3] + dy)];
    if (object.circle) out.circle = { ...object.circle, center: shift(object.circle.center) };
    if (object.polygon) out.polygon = object.polygon.map(shift);
    if (object.segment) out.segment = object.segment.map(shift);
    return out;
  }
  // A body's reference point, which snapping puts on the grid.
  const anchor = (object) => (object.rect ? [object.rect[0], object.rect[1]]
    : object.circle ? object.circle.center : (object.polygon || object.segment)[0]);

  function moveResized(object, handle, index, to) {
    const out = { ...object };
    if (handle === 'corner') {
      // The opposite corner stays where it is.
      const [x0, y0, x1, y1] = object.rect;
      const corners = [[x0, y0], [x1, y0], [x1, y1], [x0, y1]];
      const fixed = corners[(index + 2) % 4];
      out.rect = [Math.min(fixed[0], to[0]), Math.min(fixed[1], to[1]), Math.max(fixed[0], to[0]), Math.max(fixed[1], to[1])];
    } else if (handle === 'radius') {
      const [cx, cy] = object.circle.center;
      out.circle = { ...object.circle, radius: Math.max(0, tidy(Math.hypot(to[0] - cx, to[1] - cy))) };
    } else if (handle === 'vertex') {
      const key = object.polygon ? 'polygon' : 'segment';
      out[key] = object[key].map((p, i) => (i === index ? to : p));
    }
    return out;
  }

  // A click on a node of the tree (for an exercise): its line of the
  // simulation, "LABEL: ", written at the end of the submission.
  function writeNodeLine(label) {
    const area = $('submission');
    const text = area.value;
    area.value = `${text}${text === '' || text.endsWith('\n') ? '' : '\n'}${label}: `;
    area.focus();
    area.setSelectionRange(area.value.length, area.value.length);
  }

  function startDrag(event) {
    const target = event.target.closest('[data-handle], [data-object], [data-node]');
    if (!$('frame').querySelector('svg') || !frame?.view) return;
    // The frame is drawn anew at every change: map through the one shown now.
    const pointWorld = (e) => {
      const svg = $('frame').querySelector('svg');
      const point = new DOMPoint(e.clientX, e.clientY).matrixTransform(svg.getScreenCTM().inverse());
      return toWorld(frame.view, point.x, point.y);
    };
    if ($('point-mode').checked) {
      const [x, y] = pointWorld(event);
      const answer = request({ op: 'locate', point: [x, y], ...frameSize() });
      if (answer) {
        pointAnswer = answer;
        draw();
      }
      return;
    }
    if (!target) {
      // A click beside every body: nothing is selected any more.
      if (selected) {
        selected = null;
        draw();
      }
      return;
    }
    if (target.dataset.node) {
      event.preventDefault();
      writeNodeLine(target.dataset.node);
      return;
    }
    event.preventDefault();
    const start = pointWorld(event);
    const ray = state.ray;
    const scene = state.scene;
    const handle = target.dataset.handle;
    const index = Number(target.dataset.index);
    const id = target.dataset.object || (['corner', 'radius', 'vertex'].includes(handle) ? selected : null);
    const original = id ? scene.objects.find((o) => o.id === id) : null;
    const before = snapshot();
    // A body pressed is selected: its resize handles show once it is let go.
    const newlySelected = Boolean(target.dataset.object) && selected !== id;
    if (target.dataset.object) selected = id;
    let pending = null;
    let scheduled = false;
    const flush = () => {
      scheduled = false;
      if (pending) update(pending);
      pending = null;
    };
    const move = (e) => {
      const [x, y] = pointWorld(e);
      if (handle === 'ray-origin') {
        const origin = [snap(ray.origin[0] + x - start[0]), snap(ray.origin[1] + y - start[1])];
        pending = { ray: { origin, direction: ray.direction } };
      } else if (handle === 'ray-direction') {
        const to = [snap(ray.origin[0] + ray.direction[0] + x - start[0]), snap(ray.origin[1] + ray.direction[1] + y - start[1])];
        const direction = [to[0] - ray.origin[0], to[1] - ray.origin[1]];
        if (direction[0] === 0 && direction[1] === 0) return;
        pending = { ray: { origin: ray.origin, direction } };
      } else if (original && handle) {
        const from = resizePoints(original)[index]?.at;
        if (!from) return;
        const to = [tidy(from[0] + x - start[0]), tidy(from[1] + y - start[1])];
        pending = { scene: { ...scene, objects: scene.objects.map((o) => (o.id === id ? moveResized(o, handle, index, to) : o)) } };
      } else if (original) {
        const a = anchor(original);
        const dx = tidy(a[0] + x - start[0]) - a[0];
        const dy = tidy(a[1] + y - start[1]) - a[1];
        if (dx === 0 && dy === 0 && !pending) return;
        pending = { scene: { ...scene, objects: scene.objects.map((o) => (o.id === id ? moved(o, dx, dy) : o)) } };
      }
      // One rebuild per animation frame, however fast the pointer moves.
      if (!scheduled) {
        scheduled = true;
        requestAnimationFrame(flush);
      }
    };
    const end = (e) => {
      document.removeEventListener('pointermove', move);
      document.removeEventListener('pointerup', end);
      document.removeEventListener('pointercancel', end);
      document.body.classList.remove('dragging');
      move(e);
      const changed = Boolean(pending) || scheduled;
      flush();
      if (!sameDocument(before, snapshot())) remember(before);
      // A click without a move: the selection's handles are drawn.
      if (!changed && newlySelected) draw();
      updateEditButtons();
    };
    document.body.classList.add('dragging');
    document.addEventListener('pointermove', move);
    document.addEventListener('pointerup', end);
    document.addEventListener('pointercancel', end);
  }

  // --- check my simulation: the grader in the WebAssembly ------------------------

  function check() {
    const answer = request({ op: 'grade', submission: $('submission').value });
    if (!answer) return;
    lastGrade = answer;
    const g = answer.grade;
    $('score').textContent = `${g.score} / ${g.max_score} ${strings().points}`;
    $('feedback').textContent = answer.feedback;
    $('mistake-figure').replaceChildren(...(answer.figure ? [paint(answer.figure.display_list)] : []));
  }

  // --- downloads -----------------------------------------------------------------

  function download(name, text, type) {
    const link = document.createElement('a');
    link.href = `data:${type};charset=utf-8,${encodeURIComponent(text)}`;
    link.download = name;
    document.body.append(link);
    link.click();
    link.remove();
  }

  // --- start ---------------------------------------------------------------------

  function load(document_, options) {
    const answer = request({ op: 'load', document: document_, ...(options ? { options } : {}) });
    if (!answer) return false;
    exercise = answer.exercise;
    $('check').hidden = !exercise?.gradable;
    if (exercise?.gradable) $('submission').value = `exercise ${exercise.id}\n`;
    const select = $('structure');
    select.replaceChildren();
    if (exercise?.has_tree) select.append(new Option(`${exercise.id}`, 'exercise'));
    for (const name of answer.structures) select.append(new Option(name, name));
    current = 0;
    apply_answer(answer);
    showSettings();
    return true;
  }

  // Scene or exercise files from the user's disk, read here and opened by
  // the session as the page's own document would be; a file's name heads
  // any error. An exercise names its scene (and tree) by a path: a file of
  // that name dropped or opened with it takes its place. The undo history
  // belongs to the document before.
  async function openFiles(fileList) {
    const files = [...fileList];
    const read = [];
    for (const file of files) {
      try {
        read.push({ name: file.name, document: JSON.parse(await file.text()) });
      } catch (error) {
        $('status').textContent = `${file.name} ${strings().not_json}: ${error.message}`;
        return false;
      }
    }
    if (!read.length) return false;
    const main = read.find((f) => String(f.document?.format).startsWith('scenetree/exercise')) || read[0];
    const document_ = main.document;
    for (const key of ['scene', 'tree']) {
      if (typeof document_?.[key] !== 'string') continue;
      const base = document_[key].split(/[\\/]/).pop();
      const given = read.find((f) => f !== main && f.name === base);
      if (!given) {
        $('status').textContent = strings().needs_file(main.name, key, document_[key], base);
        return false;
      }
      document_[key] = given.document;
    }
    if (!load(document_)) {
      $('status').textContent = `${main.name}: ${$('status').textContent}`;
      return false;
    }
    undoStack.length = 0;
    redoStack.length = 0;
    selected = null;
    edited = true;
    const title = exercise?.title ? exercise.title[state.options.language] || exercise.title.en : '';
    const heading = exercise ? `${exercise.id}: ${title}` : state.scene.name || main.name;
    $('title').textContent = `${titlePrefix}${heading}`;
    document.title = $('title').textContent;
    draw();
    return true;
  }

  let titlePrefix = '';  // "Playground – " in the page's language

  async function start() {
    // No fetch in the module's scope: the wasm is read from its data URI, never requested.
    core = await createScenetreeCore({ print: () => {}, printErr: () => {} });
    const initial = JSON.parse($('initial-document').textContent);
    const heading = $('title').textContent;
    titlePrefix = heading.includes(' – ') ? heading.slice(0, heading.indexOf(' – ') + 3) : '';
    if (!load(initial.document, initial.options)) return;
    const { step, saved, broken } = readFragment();
    const answer = saved ? request({ op: 'update', ...saved }) : null;
    if (answer) {
      apply_answer(answer);
      showSettings();
    }
    current = step ? Math.max(0, Math.min(state.trace.steps.length - 1, step - 1)) : 0;
    draw();
    // Said after the first frame, whose request clears the status line.
    if (broken || (saved && !answer))
      $('status').textContent = strings().broken_link;

    for (const id of ['structure', 'split', 'method', 'volume', 'mode', 'language']) $(id).addEventListener('change', () => readSettings(id));
    for (const id of ['cells', 'max_depth', 'max_objects']) $(id).addEventListener('change', () => readSettings(id));
    $('mailbox').addEventListener('change', () => readSettings('mailbox'));
    $('point-mode').addEventListener('change', () => { pointAnswer = null; showSettings(); if (!$('point-mode').checked) $('hint').textContent = strings().hint; draw(); });
    $('first').addEventListener('click', () => go(0));
    $('back').addEventListener('click', () => go(current - 1));
    $('forward').addEventListener('click', () => go(current + 1));
    $('last').addEventListener('click', () => go(state.trace.steps.length - 1));
    $('play').addEventListener('click', togglePlay);
    $('check-button').addEventListener('click', check);
    $('timeline').addEventListener('input', () => go(Number($('timeline').value) - 1));
    $('frame').addEventListener('pointerdown', startDrag);
    window.addEventListener('hashchange', () => {
      const { step } = readFragment();
      if (step) go(step - 1);
    });
    let wasNarrow = narrow();
    window.addEventListener('resize', () => { if (narrow() !== wasNarrow) { wasNarrow = narrow(); pointAnswer = null; draw(); } });
    document.addEventListener('keydown', (event) => {
      // In a field the browser's own keys (its undo too) are the field's.
      if (event.target.closest('input, select, textarea')) return;
      if ((event.ctrlKey || event.metaKey) && !event.altKey) {
        const key = event.key.toLowerCase();
        const action = key === 'z' ? (event.shiftKey ? redo : undo) : key === 'y' ? redo : null;
        if (action) {
          event.preventDefault();
          action();
        }
        return;
      }
      if (event.altKey || event.ctrlKey || event.metaKey) return;
      const actions = { ArrowLeft: () => go(current - 1), ArrowRight: () => go(current + 1),
        Home: () => go(0), End: () => go(state.trace.steps.length - 1), ' ': togglePlay,
        Delete: deleteSelected, Backspace: deleteSelected };
      const action = actions[event.key];
      if (!action) return;
      event.preventDefault();
      action();
    });
    $('add-rect').addEventListener('click', () => addBody('rect'));
    $('add-circle').addEventListener('click', () => addBody('circle'));
    $('add-polygon').addEventListener('click', () => addBody('polygon'));
    $('delete').addEventListener('click', deleteSelected);
    $('undo').addEventListener('click', undo);
    $('redo').addEventListener('click', redo);
    $('open-file').addEventListener('change', () => {
      openFiles($('open-file').files).finally(() => { $('open-file').value = ''; });
    });
    // A scene or exercise file dropped anywhere on the page opens there.
    const carriesFiles = (event) => [...(event.dataTransfer?.types || [])].includes('Files');
    document.addEventListener('dragover', (event) => {
      if (!carriesFiles(event)) return;
      event.preventDefault();
      event.dataTransfer.dropEffect = 'copy';
      document.body.classList.add('drop-target');
    });
    document.addEventListener('dragleave', (event) => {
      if (!event.relatedTarget) document.body.classList.remove('drop-target');
    });
    document.addEventListener('drop', (event) => {
      if (!carriesFiles(event)) return;
      event.preventDefault();
      document.body.classList.remove('drop-target');
      openFiles(event.dataTransfer.files);
    });
    $('download-scene').addEventListener('click', () => download('scene.json', JSON.stringify(state.scene, null, 2), 'application/json'));
    $('download-tree').addEventListener('click', () => download('tree.json', JSON.stringify(state.trace.tree, null, 2), 'application/json'));
    $('download-trace').addEventListener('click', () => download('trace.json', JSON.stringify(state.trace, null, 2), 'application/json'));
    $('download-svg').addEventListener('click', () => {
      download(`step-${current + 1}.svg`, svgMarkup(frame.display_list), 'image/svg+xml');
    });

    // For automated checks: the state in the project's formats, and a way to set it.
    window.scenetree = {
      state: () => JSON.parse(JSON.stringify(state)),
      setState: (partial) => {
        const request_ = {};
        for (const key of ['scene', 'structure', 'options', 'ray']) if (partial && key in partial) request_[key] = partial[key];
        const answer = request({ op: 'update', ...request_ });
        if (!apply_answer(answer)) return false;
        if (partial && Number.isInteger(partial.step)) current = Math.max(0, Math.min(state.trace.steps.length - 1, partial.step));
        showSettings();
        draw();
        return true;
      },
      step: () => current,
      lastGrade: () => lastGrade && JSON.parse(JSON.stringify(lastGrade)),
      request: (body) => request(body),
    };
    document.documentElement.classList.add('ready');
  }

  start().catch((error) => { $('status').textContent = String(error); });
})();
