// The Train and Evaluate panels: PPO and the Table I campaign run in module Web Workers while
// the race keeps animating; a trained policy becomes the RL mode's, a corrupt upload is
// refused and the policy stays; the campaign's rows equal the native CLI's.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { BIN, ROOT, SCREENSHOTS, openPage, useServerAndBrowser } from './harness.mjs';

const env = useServerAndBrowser();

const hooks = (page, name, arg) => page.evaluate(([n, a]) => window.overtake[n](a), [name, arg]);
const raceStep = async (page) => (await hooks(page, 'state')).step;

/**
 * The training-curve canvas: how many pixels are drawn (any alpha), and where (a
 * position-weighted checksum), so a redraw with more updates shows even when the autoscaled
 * lines cover fewer pixels than before.
 */
const curvePixels = (page) =>
  page.evaluate(() => {
    const canvas = document.getElementById('train-curves');
    const data = canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height).data;
    let count = 0;
    let checksum = 0;
    for (let i = 3; i < data.length; i += 4) {
      if (data[i] > 0) {
        count += 1;
        checksum = (checksum * 31 + i * data[i]) % 1000000007;
      }
    }
    return { count, checksum };
  });

/** Polls `fn()` until it returns a truthy value (or fails after `timeout` ms). */
async function until(fn, what, timeout = 120000) {
  const deadline = Date.now() + timeout;
  for (;;) {
    const value = await fn();
    if (value) return value;
    if (Date.now() > deadline) throw new Error(`timed out waiting for ${what}`);
    await new Promise((r) => setTimeout(r, 100));
  }
}

test('training runs in a worker while the race animates; its policy can be used; a bad upload is refused', async () => {
  const { page, errors } = await openPage(env.context, env.url);
  assert.equal(await page.isHidden('#train-panel'), true, 'the panel starts collapsed');
  await page.click('#train-toggle');
  assert.equal(await page.isVisible('#train-panel'), true);
  assert.equal(await page.getAttribute('#train-toggle', 'aria-expanded'), 'true');
  const shipped = (await hooks(page, 'policy')).name;
  // Eight updates of 2 envs × 128 steps; an episode lasts up to 150 steps, so the curves have
  // points from the second update on. Eight, not four: the pause takes effect between updates
  // (about 0.5 s each), and with four a busy CI machine once let the last two run before the
  // click arrived.
  await page.evaluate(() => {
    window.__training = window.overtake.train({ steps: 2048 });
  });
  const stepAtStart = await raceStep(page);
  await until(async () => (await hooks(page, 'trainingState')).updates >= 2, 'two updates');
  await page.click('#train-pause');
  await until(async () => (await hooks(page, 'trainingState')).state === 'paused', 'the pause');
  const paused = await hooks(page, 'trainingState');
  assert.ok(paused.updates >= 2 && paused.updates < 8, `paused after ${paused.updates} updates`);
  const stepWhilePaused = await raceStep(page);
  assert.ok(stepWhilePaused > stepAtStart, `the race animates during training: ${stepAtStart} -> ${stepWhilePaused}`);
  const pixelsPaused = await curvePixels(page);
  assert.equal(await page.textContent('#train-pause'), 'Resume');
  await page.click('#train-pause');
  const result = await page.evaluate(() => window.__training);
  assert.equal(result.updates, 8);
  assert.equal(result.env_steps, 2048);
  assert.deepEqual(result.logs.map((l) => l.update), [1, 2, 3, 4, 5, 6, 7, 8]);
  assert.deepEqual(result.logs.map((l) => l.env_steps), Array.from({ length: 8 }, (_, k) => 256 * (k + 1)));
  const state = await hooks(page, 'trainingState');
  assert.equal(state.state, 'done');
  assert.equal(await page.$eval('#train-progress', (p) => [p.value, p.max].join('/')), '2048/2048');
  const pixelsDone = await curvePixels(page);
  assert.ok(pixelsPaused.count > 0 && pixelsDone.count > 0, 'the curves are drawn');
  assert.notEqual(pixelsDone.checksum, pixelsPaused.checksum, 'the curves were redrawn with the updates after the pause');
  // The updates after the pause can end within one 0.35 s race step, so wait for the next step.
  await until(async () => (await raceStep(page)) > stepWhilePaused, 'the race to go on animating', 10000);
  console.log(`train: setup ${state.setup_ms.toFixed(0)} ms, ${state.mean_update_ms.toFixed(0)} ms per update (256 env steps)`);

  await page.click('#train-use');
  await until(async () => (await hooks(page, 'policy')).name !== shipped, 'the trained policy');
  const trained = await hooks(page, 'policy');
  assert.equal(trained.name, 'trained-2048-steps.safetensors');
  assert.equal(trained.active, true);
  assert.equal(trained.error, null);
  assert.equal(await page.inputValue('#policy-choice'), 'local', 'a trained policy is none of the shipped ones');
  await page.screenshot({ path: join(SCREENSHOTS, 'train-panel.png') });

  await page.setInputFiles('#train-upload', {
    name: 'broken.safetensors', mimeType: 'application/octet-stream', buffer: Buffer.from('not a checkpoint'),
  });
  await page.waitForSelector('#train-error:not([hidden])');
  assert.match(await page.textContent('#train-error'),
    /^Upload rejected, the current policy stays: broken\.safetensors: corrupt checkpoint/);
  const kept = await hooks(page, 'policy');
  assert.deepEqual([kept.name, kept.active, kept.error], [trained.name, true, null]);
  assert.equal(await page.inputValue('#mode'), 'rl');
  // The downloaded checkpoint is a file the upload takes back.
  const [saved] = await Promise.all([page.waitForEvent('download'), page.click('#train-download')]);
  assert.equal(saved.suggestedFilename(), 'overtake-trained-2048-steps.safetensors');
  const bytes = readFileSync(await saved.path());
  assert.ok(bytes.length > 1000, `${bytes.length} bytes`);
  await page.setInputFiles('#train-upload', { name: 'mine.safetensors', mimeType: 'application/octet-stream',
    buffer: bytes });
  await until(async () => (await hooks(page, 'policy')).name === 'mine.safetensors', 'the uploaded policy');
  assert.equal(await page.isHidden('#train-error'), true);
  assert.deepEqual(errors, []);
  await page.close();
});

test('a campaign in the worker gives the native CLI rows while the race animates', async () => {
  const { page, errors } = await openPage(env.context, env.url);
  assert.equal(await hooks(page, 'selectTrack', 'oval.json'), true);
  await page.click('#eval-toggle');
  const before = await raceStep(page);
  // RL runs with the page's current policy, the shipped one, which the CLI uses by default.
  const { rows } = await hooks(page, 'evaluate', { scenarios: 2, opponent: 'raceline', modes: ['nr', 'rl'] });
  const state = await hooks(page, 'evaluationState');
  assert.deepEqual([state.state, state.done, state.total], ['done', 4, 4]);
  assert.ok((await raceStep(page)) > before, 'the race animates during the campaign');
  const cli = JSON.parse(execFileSync(BIN, ['campaign', '--track', 'oval', '--opponent', 'raceline',
    '--modes', 'nr,rl', '--scenarios', '2', '--threads', '1', '--json'], { cwd: ROOT, encoding: 'utf8' }));
  assert.deepEqual(rows, cli.rows, 'page and CLI rows differ');
  for (const field of ['mode', 'scenarios', 'collision_rate', 'mean_overtake_time_s', 'overtakes_per_lap',
    'fallback_steps']) {
    assert.ok(field in rows[0], `row field ${field}`);
  }
  const cells = await page.$$eval('#eval-table tbody tr', (trs) => trs.map((tr) =>
    [...tr.children].map((td) => td.textContent)));
  assert.deepEqual(cells.map((c) => c[0]), ['nr', 'rl']);
  assert.equal(cells[0][1], cli.rows[0].collision_rate.toFixed(1));
  const [low, high] = cli.rows[0].collision_ci95_pct;
  assert.equal(cells[0][2], `${low.toFixed(1)}–${high.toFixed(1)}`);
  assert.ok(low <= cli.rows[0].collision_rate && cli.rows[0].collision_rate <= high && high - low > 50,
    `2 scenarios leave a wide interval: ${low}–${high}`);
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#eval-csv')]);
  assert.equal(download.suggestedFilename(), 'overtake-campaign-oval-raceline-2.csv');
  const csv = readFileSync(await download.path(), 'utf8').trim().split('\n');
  assert.equal(csv[0], 'mode,scenarios,collision_rate,mean_overtake_time_s,overtakes_per_lap,fallback_steps,'
    + 'collision_ci95_low_pct,collision_ci95_high_pct');
  assert.deepEqual(csv[1].split(',').slice(6).map(Number), cli.rows[0].collision_ci95_pct);
  assert.equal(csv[1].split(',')[0], 'nr');
  assert.equal(Number(csv[1].split(',')[2]), cli.rows[0].collision_rate);
  console.log(`evaluate: ${state.mean_scenario_ms.toFixed(0)} ms per scenario (oval, raceline, nr and rl)`);
  await page.screenshot({ path: join(SCREENSHOTS, 'eval-panel.png') });
  assert.deepEqual(errors, []);
  await page.close();
});

test('with the Shield box on, the campaign runs mode rl behind the shield, as campaign --shield', async () => {
  const { page, errors } = await openPage(env.context, env.url);
  assert.equal(await hooks(page, 'selectTrack', 'oval.json'), true);
  await page.click('#eval-toggle');
  await page.check('#shield');
  await page.waitForFunction(() => window.overtake.policy().shield_s === 4);
  const { rows } = await hooks(page, 'evaluate', { scenarios: 1, opponent: 'reactive', modes: ['nr', 'rl'] });
  const state = await hooks(page, 'evaluationState');
  const policyName = (await hooks(page, 'policy')).name;
  assert.equal(state.selector, `${policyName} + shield 4 s`);
  assert.match(policyName, /overtake-rl\.safetensors$/);
  assert.equal(state.shield_s, 4);
  const cli = JSON.parse(execFileSync(BIN, ['campaign', '--track', 'oval', '--opponent', 'reactive',
    '--modes', 'nr,rl', '--scenarios', '1', '--shield', '4', '--threads', '1', '--json'],
  { cwd: ROOT, encoding: 'utf8' }));
  assert.equal(cli.shield_s, 4);
  assert.deepEqual(rows, cli.rows, 'page and CLI rows differ behind the shield');
  assert.ok((await page.textContent('#eval-table caption')).endsWith(`, rl: ${policyName} + shield 4 s`));
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#eval-csv')]);
  assert.equal(download.suggestedFilename(), 'overtake-campaign-oval-reactive-1-shield4.csv');
  // A campaign without rl is not shielded (the CLI refuses --shield without rl).
  await hooks(page, 'evaluate', { scenarios: 1, opponent: 'reactive', modes: ['nr'] });
  const bare = await hooks(page, 'evaluationState');
  assert.deepEqual([bare.selector, bare.shield_s], ['', null]);
  assert.deepEqual(errors, []);
  await page.close();
});

test('a campaign with N out of range or on an unshipped track is refused with the reason', async () => {
  const { page, errors } = await openPage(env.context, env.url);
  await page.click('#eval-toggle');
  const message = (arg) => page.evaluate((a) => window.overtake.evaluate(a).then(() => 'ran', (e) => e.message), arg);
  assert.match(await message({ scenarios: 0, opponent: 'reactive', modes: ['nr'] }),
    /^scenarios is 0, must be a whole number within 1\.\.=1000/);
  assert.match(await page.textContent('#eval-error'), /scenarios is 0/);
  assert.match(await message({ scenarios: 2, opponent: 'nobody', modes: ['nr'] }), /^opponent is `nobody`/);
  const csv = '# x_m,y_m,w_tr_right_m,w_tr_left_m\n' +
    Array.from({ length: 120 }, (_, i) => {
      const a = (2 * Math.PI * i) / 120;
      return `${(300 * Math.cos(a)).toFixed(3)},${(150 * Math.sin(a)).toFixed(3)},6,6`;
    }).join('\n');
  assert.equal(await page.evaluate((t) => window.overtake.loadTrackText('mine.csv', t), csv), true);
  assert.match(await message({ scenarios: 2, opponent: 'reactive', modes: ['nr'] }),
    /^track mine\.csv is not a shipped track/);
  assert.deepEqual(errors, []);
  await page.close();
});
