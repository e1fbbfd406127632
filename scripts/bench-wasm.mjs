// Medians in the wasm build, in Node (see scripts/bench-wasm): the planning cycle, policy inference, a PPO update
// and a mode-rl world step, bare and behind the shield.
import { createRequire } from 'node:module';
import { readFileSync } from 'node:fs';
import { performance } from 'node:perf_hooks';

const require = createRequire(import.meta.url);
const { PlannerBench, PpoBench, WorldBench } = require('../target/pkg-node/overtake.js');
const runs = Number(process.argv[2] ?? 200);
const track = readFileSync(new URL('../tracks/yas_marina.json', import.meta.url), 'utf8');

/** Median of `count` timed calls of `fn` in µs, after a second of warm-up calls (not a count: V8
 * tiers the module up when its budget runs out, and 20 cycles (12 ms) sometimes ended before
 * that, once giving 891 µs for a 555 µs cycle). */
const median = (fn, count) => {
  for (const start = performance.now(); performance.now() - start < 1000; ) fn();
  const times = [];
  for (let i = 0; i < count; i += 1) {
    const t0 = performance.now();
    fn();
    times.push((performance.now() - t0) * 1000);
  }
  times.sort((a, b) => a - b);
  return times[Math.floor(count / 2)];
};

for (const [lateral, speed, relative] of [[15, 40, false], [15, 40, true]]) {
  const bench = new PlannerBench(track, lateral, speed, relative);
  let feasible = 0;
  const cycleUs = median(() => { feasible = bench.cycle(); }, runs);
  const candidates = bench.candidates();
  console.log(JSON.stringify({
    runtime: `node ${process.versions.node} wasm`,
    candidates,
    points_per_candidate: 30,
    cycle_us_median: Math.round(cycleUs),
    per_candidate_ns: Math.round((cycleUs * 1000) / candidates),
    feasible,
    runs,
  }));
}

// The RL policy at the racing sizes: batch-1 inference and one PPO update (4 × 512 steps of a
// synthetic env, 10 epochs of 64-sample minibatches).
{
  const ppo = new PpoBench(4, 512);
  const infer = [];
  for (let i = 0; i < 2000; i += 1) ppo.infer(); // warm-up
  for (let batch = 0; batch < 21; batch += 1) { // batches of 200: one call is near the clock's step
    const t0 = performance.now();
    for (let i = 0; i < 200; i += 1) ppo.infer();
    infer.push(((performance.now() - t0) * 1000) / 200);
  }
  infer.sort((a, b) => a - b);
  ppo.update(); // warm-up
  const updates = [];
  for (let i = 0; i < 3; i += 1) {
    const t0 = performance.now();
    ppo.update();
    updates.push(performance.now() - t0);
  }
  updates.sort((a, b) => a - b);
  console.log(JSON.stringify({
    runtime: `node ${process.versions.node} wasm`,
    policy_batch1_us_median: Number(infer[10].toFixed(2)),
    ppo_update_ms_median: Math.round(updates[1]),
  }));
}

// One world step in mode rl with the shipped policy (benches/world.rs natively): the ego 10 steps
// into a race 30 m behind the reactive car on Yas Marina, bare and behind the 4 s shield. Each
// timed call copies the warm world first; the copy's own median is printed to subtract.
{
  const policy = readFileSync(new URL('../www/policies/overtake-rl.safetensors', import.meta.url));
  const bare = new WorldBench(policy, 0);
  const shielded = new WorldBench(policy, 4);
  const copyUs = median(() => bare.copyOnly(), 200);
  const bareUs = median(() => bare.step(), 100);
  const shieldedUs = median(() => shielded.step(), 31);
  console.log(JSON.stringify({
    runtime: `node ${process.versions.node} wasm`,
    world_step_rl_us_median: Math.round(bareUs),
    world_step_rl_shield_4s_us_median: Math.round(shieldedUs),
    shield_over_bare: Number((shieldedUs / bareUs).toFixed(2)),
    world_copy_us_median: Math.round(copyUs),
  }));
}
