// Median wall time of one planning cycle in the wasm build, in Node (see scripts/bench-wasm).
import { createRequire } from 'node:module';
import { readFileSync } from 'node:fs';
import { performance } from 'node:perf_hooks';

const require = createRequire(import.meta.url);
const { PlannerBench } = require('../target/pkg-node/overtake.js');
const runs = Number(process.argv[2] ?? 200);
const track = readFileSync(new URL('../tracks/yas_marina.json', import.meta.url), 'utf8');

for (const [lateral, speed, relative] of [[15, 40, false], [15, 40, true]]) {
  const bench = new PlannerBench(track, lateral, speed, relative);
  for (let i = 0; i < 20; i += 1) bench.cycle(); // warm-up: compile and tier up
  const times = [];
  let feasible = 0;
  for (let i = 0; i < runs; i += 1) {
    const t0 = performance.now();
    feasible = bench.cycle();
    times.push((performance.now() - t0) * 1000);
  }
  times.sort((a, b) => a - b);
  const median = times[Math.floor(runs / 2)];
  const candidates = bench.candidates();
  console.log(JSON.stringify({
    runtime: `node ${process.versions.node} wasm`,
    candidates,
    points_per_candidate: 30,
    cycle_us_median: Math.round(median),
    per_candidate_ns: Math.round((median * 1000) / candidates),
    feasible,
    runs,
  }));
}
