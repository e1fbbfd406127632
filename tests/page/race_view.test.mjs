// The page races the World: opponents and their predictions are drawn, the race advances, the
// scenario controls rebuild it (or refuse bad values and keep it), and a run to the end gives
// the same digest as the native CLI. The CLI is the binary that serves the page (scripts/test
// builds it in debug, where this crate is optimised too): Rust never reorders or fuses float
// operations, so a debug, release or wasm build of one run gives one digest.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { join } from 'node:path';
import { BIN, ROOT, SCREENSHOTS, canvasProbe, colourDistance, hex, openPage, useServerAndBrowser } from './harness.mjs';

// Fills of src/web/render_race.rs.
const OPPONENT = hex('#ea580c');
const EGO = hex('#0f766e');
const COLLISION = hex('#dc2626');

const env = useServerAndBrowser();

const state = (page) => page.evaluate(() => window.overtake.state());
const metrics = (page) => page.evaluate(() => window.overtake.metrics());

/** The canvas pixels at the opponents' drawn centres (CSS px from the hook, read at device px). */
async function opponentPixels(page) {
  const css = await page.evaluate(() => window.overtake.opponentProbe());
  const dpr = await page.evaluate(() => window.devicePixelRatio);
  const probe = await canvasProbe(page, css.map((v) => v * dpr));
  return { css, samples: probe.samples, hash: probe.hash };
}

test('opponents are drawn in their own colour, ahead of the ego', async () => {
  const { page, errors } = await openPage(env.context, env.url);
  await page.evaluate(() => window.overtake.pause());
  // The race plays from the first frame; on a busy machine a step may pass before the pause.
  await page.evaluate(() => window.overtake.reset());
  const { css, samples } = await opponentPixels(page);
  assert.equal(css.length, 2, 'one opponent at the start');
  assert.ok(colourDistance(samples[0], OPPONENT) < 30, `opponent pixel ${samples[0]}`);
  assert.ok(colourDistance(samples[0], EGO) > 100);
  const m = await metrics(page);
  assert.equal(m.opponents, 1);
  assert.ok(Math.abs(m.gap_m - 60) < 1e-9, `gap ${m.gap_m}`);
  assert.match(await page.textContent('#metrics'), /Gap Δs\+60\.0 m/);
  await page.screenshot({ path: join(SCREENSHOTS, 'race-opponent.png') });
  assert.deepEqual(errors, []);
  await page.close();
});

test('the race advances while playing, 0.35 s per step, faster at max speed', async () => {
  const { page, errors } = await openPage(env.context, env.url);
  const first = await state(page);
  await page.waitForTimeout(1200);
  const second = await state(page);
  assert.ok(second.step >= first.step + 2, `steps ${first.step} -> ${second.step}`);
  assert.ok(second.step <= first.step + 6, `1x runs in real time: ${first.step} -> ${second.step}`);
  assert.equal(second.time_s, 0.35 * second.step);
  assert.notEqual(second.digest, first.digest);
  assert.match(await page.textContent('#metrics'), new RegExp(`step ${second.step}|step ${second.step + 1}`));
  await page.selectOption('#speed', 'max');
  await page.waitForTimeout(1000);
  const third = await state(page);
  assert.ok(third.step >= second.step + 10 || third.end !== null, `max: ${second.step} -> ${third.step}`);
  assert.deepEqual(errors, []);
  await page.close();
});

test('the scenario controls rebuild the race with a new gap, kind and seed', async () => {
  const { page, errors } = await openPage(env.context, env.url);
  await page.evaluate(() => window.overtake.pause());
  const before = await opponentPixels(page);
  await page.selectOption('#opp-kind', 'raceline');
  await page.fill('#opp-gap', '120');
  await page.fill('#opp-offset', '1.5');
  await page.fill('#seed', '7');
  await page.click('#apply-scenario');
  const s = await state(page);
  assert.equal(s.step, 0);
  const m = await metrics(page);
  assert.ok(Math.abs(m.gap_m - 120) < 1e-9, `gap ${m.gap_m}`);
  // The page's default mode is RL.
  assert.equal(await page.evaluate(() => window.overtake.link()),
    'v1.t=yas_marina;seed=7;ego=0,0,-;mode=rl;opp=raceline,120,1.5,-;respawn=1;dist=-');
  const after = await opponentPixels(page);
  assert.ok(colourDistance(after.samples[0], OPPONENT) < 30, `opponent pixel ${after.samples[0]}`);
  const moved = Math.hypot(after.css[0] - before.css[0], after.css[1] - before.css[1]);
  assert.ok(moved > 20, `the opponent moved ${moved} CSS px on screen`);
  // No opponent: none drawn, no gap.
  await page.evaluate(() => window.overtake.setScenario({ kind: 'none' }));
  assert.deepEqual(await page.evaluate(() => window.overtake.opponentProbe()), []);
  assert.equal((await metrics(page)).gap_m, null);
  assert.equal(await page.isHidden('#error'), true);
  assert.deepEqual(errors, []);
  await page.close();
});

test('a bad gap shows the error banner naming the field and keeps the race', async () => {
  const { page, errors } = await openPage(env.context, env.url);
  await page.evaluate(() => {
    window.overtake.pause();
    window.overtake.stepOnce();
    window.overtake.stepOnce();
  });
  const before = await state(page);
  const link = await page.evaluate(() => window.overtake.link());
  const message = await page.evaluate(() =>
    window.overtake.setScenario({ gap: 5000 }).then(() => 'accepted', (error) => error.message));
  assert.match(message, /^gap: opponents\[0\]\.gap_m is 5000, must be within 6\.\.=2000$/);
  await page.waitForSelector('#error:not([hidden])');
  assert.match(await page.textContent('#error'), /gap.*5000/);
  assert.deepEqual(await state(page), before);
  assert.equal(await page.evaluate(() => window.overtake.link()), link);
  // Typed in the form: text and an offset off the track are refused the same way.
  await page.fill('#opp-gap', 'abc');
  await page.click('#apply-scenario');
  assert.match(await page.textContent('#error'), /^Scenario not applied: gap: `abc` is not a number/);
  await page.fill('#opp-gap', '60');
  await page.fill('#opp-offset', '25');
  await page.click('#apply-scenario');
  assert.match(await page.textContent('#error'), /offset: opponents\[0\]\.n_m is 25, outside the track's room/);
  assert.deepEqual(await state(page), before);
  await page.screenshot({ path: join(SCREENSHOTS, 'race-scenario-error.png') });
  assert.deepEqual(errors, []);
  await page.close();
});

test('runToEnd gives the native CLI digest and leaves the final state on screen', async () => {
  const { page, errors } = await openPage(env.context, env.url);
  // NR here; rl_mode.test.mjs replays the default RL race.
  await page.selectOption('#mode', 'nr');
  const link = await page.evaluate(() => window.overtake.link());
  assert.match(link, /;mode=nr;/);
  const started = Date.now();
  const result = await page.evaluate(() => window.overtake.runToEnd());
  const seconds = (Date.now() - started) / 1000;
  const cli = JSON.parse(execFileSync(BIN, ['run', '--link', link, '--json'], { cwd: ROOT, encoding: 'utf8' }));
  assert.equal(cli.link, link);
  assert.match(result.digest, /^[0-9a-f]{16}$/);
  assert.equal(result.digest, cli.digest, `page and CLI digests differ (page run took ${seconds} s)`);
  assert.equal(result.collision, cli.collision);
  assert.equal(result.overtakes, cli.overtakes);
  assert.equal(result.step, cli.steps);
  const final = await state(page);
  assert.equal(final.digest, cli.digest);
  assert.equal(final.end, cli.end);
  const m = await metrics(page);
  assert.equal(m.fallback_steps, cli.fallback_steps);
  assert.equal(m.off_track_steps, cli.off_track_steps);
  assert.equal(await page.textContent('#play'), 'Play', 'paused at the end');
  if (cli.collision) {
    assert.match(await page.textContent('#metrics'), /Collisionyes, at/);
    // The marker stays on screen: a pixel on its ring is collision-red.
    const [x, y, r] = await page.evaluate(() => window.overtake.collisionProbe());
    const dpr = await page.evaluate(() => window.devicePixelRatio);
    const { samples } = await canvasProbe(page, [(x + r) * dpr, y * dpr]);
    assert.ok(colourDistance(samples[0], COLLISION) < 40, `marker pixel ${samples[0]}`);
  }
  await page.screenshot({ path: join(SCREENSHOTS, 'race-end.png') });
  assert.deepEqual(errors, []);
  await page.close();
});

test('a Close Driving lap with overtakes and respawns replays the CLI run too', async () => {
  const { page, errors } = await openPage(env.context, env.url);
  // The mode selector sets the scenario's mode: the link and the run from the start use it.
  await page.selectOption('#mode', 'cd');
  const link = await page.evaluate(() => window.overtake.link());
  assert.match(link, /;mode=cd;/);
  const result = await page.evaluate(() => window.overtake.runToEnd());
  const cli = JSON.parse(execFileSync(BIN, ['run', '--link', link, '--json'], { cwd: ROOT, encoding: 'utf8' }));
  assert.equal(result.digest, cli.digest);
  assert.equal(result.overtakes, cli.overtakes);
  assert.deepEqual(result.metrics.overtake_times_s, cli.overtake_times_s);
  assert.equal(result.metrics.lap_time_s, cli.lap_time_s);
  assert.equal(result.end, cli.end);
  if (cli.overtakes > 0) {
    assert.match(await page.textContent('#metrics'), new RegExp(`Overtakes${cli.overtakes} \\(took `));
  }
  assert.deepEqual(errors, []);
  await page.close();
});
