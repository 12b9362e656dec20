// The command's side of the playground's browser tests (Chromium's and
// Firefox's): `scenetree trace` and `scenetree grade` on what a page shows,
// and the comparison of a page's trace with the command's. Reads
// SCENETREE_BINARY, SCENETREE_WORK_DIR and SCENETREE_SOURCE_DIR, which
// tests/browser/run.sh sets.
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { writeFileSync, readdirSync, readFileSync, mkdtempSync } from 'node:fs';
import { join } from 'node:path';

const BINARY = process.env.SCENETREE_BINARY;
const WORK = process.env.SCENETREE_WORK_DIR;
const SOURCE = process.env.SCENETREE_SOURCE_DIR;
let runs = 0;

// `scenetree trace` on the page's scene, structure, options and ray: the
// page's own tree (the exercise's) is handed in with --tree.
export function commandTrace(s, { ownTree = false } = {}) {
  const n = ++runs;
  const scene = join(WORK, `pg-scene-${process.pid}-${n}.json`);
  writeFileSync(scene, JSON.stringify(s.scene));
  const args = ['trace', scene, '--ray', [...s.ray.origin, ...s.ray.direction].join(','), '--mode', s.options.mode];
  if (s.options.mailbox) args.push('--mailbox');
  if (ownTree) {
    const tree = join(WORK, `pg-tree-${process.pid}-${n}.json`);
    writeFileSync(tree, JSON.stringify(s.trace.tree));
    args.push('--tree', tree);
  } else {
    const o = s.options;
    args.push('--structure', s.structure, '--max-objects', String(o.max_objects), '--split', o.split,
      '--method', o.method, '--volume', o.volume, '--candidates', String(o.candidates),
      '--leaf-edges', String(o.leaf_edges), '--density', String(o.density));
    if (o.max_depth !== null) args.push('--max-depth', String(o.max_depth));
    if (o.cells) args.push('--cells', o.cells.join(','));
  }
  return JSON.parse(execFileSync(BINARY, args, { encoding: 'utf8' }));
}

// Equal, numbers to 1e-12 of their size: emscripten's C library (musl)
// rounds std::hypot differently from glibc in the last bit or two, so a
// circle hierarchy's t can differ there. Everything else must be the same:
// actions, nodes, stacks, cases, bodies tested, captions, the result.
export function close(got, expected, path) {
  if (typeof expected === 'number' && typeof got === 'number') {
    assert.ok(Math.abs(got - expected) <= 1e-12 * Math.max(1, Math.abs(expected)), `${path}: ${got} != ${expected}`);
    return;
  }
  if (expected === null || typeof expected !== 'object') {
    assert.equal(got, expected, path);
    return;
  }
  assert.equal(typeof got, 'object', path);
  assert.deepEqual(Object.keys(got ?? {}), Object.keys(expected), `${path}: the members`);
  for (const key of Object.keys(expected)) close(got[key], expected[key], `${path}/${key}`);
}

export function sameTrace(got, expected, what) {
  assert.equal(got.steps.length, expected.steps.length, `${what}: the number of steps`);
  got.steps.forEach((step, i) => close(step, expected.steps[i], `${what}: step ${i + 1}`));
  close(got.result, expected.result, `${what}: the result`);
  close(got, expected, what);
}

// `scenetree grade` of the same text, as a student's file "submission.txt"
// (the page grades the exercise with the reveal level it gives a student).
export function commandGrade(text, reveal, lang = 'en') {
  const dir = mkdtempSync(join(WORK, 'pg-grade-'));
  writeFileSync(join(dir, 'submission.txt'), text);
  execFileSync(BINARY, ['grade', join(SOURCE, 'exercises', 'KD1.json'), 'submission.txt', '--reveal', reveal,
    '--lang', lang, '-o', 'out'], { cwd: dir, encoding: 'utf8' });
  const [student] = readdirSync(join(dir, 'out'));
  return {
    grade: JSON.parse(readFileSync(join(dir, 'out', student, 'grade.json'), 'utf8')),
    feedback: readFileSync(join(dir, 'out', student, 'feedback.txt'), 'utf8'),
    figures: readdirSync(join(dir, 'out', student)).filter((f) => f.endsWith('.png')).map((f) => f.replace(/\.png$/, '')),
  };
}

// The wrong submission of KD1 the self-check tests grade, and the right one.
export const WRONG_KD1 = ['exercise KD1', 'student xnovak01', '1: both; push 2 A; stack 2 A', 'A: test A; stack 2',
  '2: both; push 3 D; stack 3 D', '3: both; push 4 C; stack 4 C', 'C: test C; stack 4', 'result C'].join('\n');
export const rightKd1 = () => execFileSync(BINARY, ['exercise', 'solve', 'KD1', '--text'], { encoding: 'utf8' });
