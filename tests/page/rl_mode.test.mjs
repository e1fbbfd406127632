// The page's default RL mode: the shipped policy picks the ego's weight set every step, the
// panel shows the chosen set and the action probabilities, the strip chart grows with the race
// and resets with it, a run to the end gives the native CLI digest, and a policy that cannot be
// read is reported in the page while the race goes on in NR. Nothing here depends on what the
// shipped policy chooses (it is retrained): only that its choice is the argmax.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { join } from 'node:path';
import { BIN, ROOT, SCREENSHOTS, hex, openPage, useServerAndBrowser } from './harness.mjs';

const POLICY_FILE = 'www/policies/overtake-rl.safetensors';
const CAREFUL_FILE = 'www/policies/overtake-rl-careful.safetensors';

const env = useServerAndBrowser();

const policy = (page) => page.evaluate(() => window.overtake.policy());

/** Checks the probabilities and that the panel shows their argmax as the chosen set. */
async function assertShownChoice(page) {
  const p = await policy(page);
  assert.equal(p.active, true);
  assert.equal(p.probabilities.length, p.library.length);
  assert.equal(p.library.length, 3, `library ${p.library}`);
  const sum = p.probabilities.reduce((a, b) => a + b, 0);
  assert.ok(Math.abs(sum - 1) <= 1e-5, `probabilities ${p.probabilities} sum to ${sum}`);
  assert.ok(p.probabilities.every((x) => x >= 0 && x <= 1));
  const argmax = p.probabilities.indexOf(Math.max(...p.probabilities));
  assert.equal(p.selection, argmax, `selection ${p.selection}, probabilities ${p.probabilities}`);
  assert.equal(await page.textContent('#policy-chosen'), p.library[argmax]);
  const values = await page.$$eval('.policy-bar-value', (els) => els.map((e) => e.textContent));
  assert.deepEqual(values, p.probabilities.map((x) => `${(100 * x).toFixed(1)} %`));
  assert.equal(p.history.at(-1), p.selection, 'the last history entry is the current choice');
  return p;
}

/** Pixels of the plot area in each set's colour, per set. */
async function plotPixelsBySet(page) {
  return page.evaluate((colours) => {
    const canvas = document.getElementById('policy-plot');
    const area = window.overtake.policyPlotArea();
    const data = canvas.getContext('2d').getImageData(area.x, area.y, area.width, area.height).data;
    const counts = colours.map(() => 0);
    for (let i = 0; i < data.length; i += 4) {
      if (data[i + 3] < 250) continue;
      colours.forEach((c, k) => {
        if (Math.hypot(data[i] - c[0], data[i + 1] - c[1], data[i + 2] - c[2]) < 20) counts[k] += 1;
      });
    }
    return counts;
  }, (await policy(page)).colours.map(hex));
}

test('the page opens in RL mode and shows the chosen set, the probabilities and a growing plot', async () => {
  const { page, errors } = await openPage(env.context, env.url);
  await page.evaluate(() => window.overtake.pause());
  assert.equal(await page.inputValue('#mode'), 'rl');
  assert.match(await page.evaluate(() => window.overtake.link()), /;mode=rl;/);
  assert.equal(await page.isHidden('#policy-error'), true);
  assert.equal((await policy(page)).name, 'www/policies/overtake-rl.safetensors');
  await page.evaluate(() => window.overtake.reset());
  let p = await assertShownChoice(page);
  assert.equal(p.history.length, 1);
  // The sliders show the weights of the chosen set.
  assert.equal((await page.evaluate(() => window.overtake.weights())).length, 5);
  for (let k = 0; k < 40; k += 1) await page.evaluate(() => window.overtake.stepOnce());
  p = await assertShownChoice(page);
  assert.equal(p.history.length, 41);
  assert.ok(p.history.every((i) => i >= 0 && i < 3));
  const counts = await plotPixelsBySet(page);
  const total = counts.reduce((a, b) => a + b, 0);
  assert.ok(total > 100, `plot pixels per set ${counts}`);
  // Every set chosen somewhere in the history has pixels in its colour.
  for (const set of new Set(p.history)) assert.ok(counts[set] > 0, `set ${set} not drawn: ${counts}`);
  await page.screenshot({ path: join(SCREENSHOTS, 'rl-mode.png') });
  // The plot resets with the race.
  await page.evaluate(() => window.overtake.reset());
  assert.equal((await policy(page)).history.length, 1);
  const afterReset = (await plotPixelsBySet(page)).reduce((a, b) => a + b, 0);
  assert.ok(afterReset < total / 4, `after the reset ${afterReset} plot pixels, before ${total}`);
  // Leaving RL and coming back re-plans the current step; the panel follows.
  await page.selectOption('#mode', 'nr');
  p = await policy(page);
  assert.deepEqual([p.active, p.selection, p.probabilities], [false, null, []]);
  assert.match(await page.textContent('#policy-chosen'), /^off/);
  assert.deepEqual(p.history, [-1]);
  await page.selectOption('#mode', 'rl');
  await assertShownChoice(page);
  assert.deepEqual(errors, []);
  await page.close();
});

test('an RL run to the end gives the native CLI digest with the shipped policy', async () => {
  const { page, errors } = await openPage(env.context, env.url);
  const link = await page.evaluate(() => window.overtake.link());
  assert.match(link, /;mode=rl;/);
  const result = await page.evaluate(() => window.overtake.runToEnd());
  const cli = JSON.parse(execFileSync(BIN, ['run', '--link', link, '--policy', POLICY_FILE, '--json'],
    { cwd: ROOT, encoding: 'utf8' }));
  assert.equal(cli.link, link);
  assert.equal(result.digest, cli.digest, 'page and CLI digests differ');
  assert.equal(result.step, cli.steps);
  assert.equal(result.end, cli.end);
  assert.equal(result.collision, cli.collision);
  assert.equal(result.overtakes, cli.overtakes);
  // One choice per step taken (the end makes none); the last one stays on show.
  const p = await assertShownChoice(page);
  assert.equal(p.history.length, result.step);
  await page.screenshot({ path: join(SCREENSHOTS, 'rl-mode-end.png') });
  assert.deepEqual(errors, []);
  await page.close();
});

test('the careful policy: picked in the page, named in the link, and a link replays with it as the CLI does', async () => {
  const { page, errors } = await openPage(env.context, env.url);
  await page.evaluate(() => window.overtake.pause());
  assert.equal(await page.inputValue('#policy-choice'), 'shipped');
  await page.selectOption('#mode', 'nr');
  await page.selectOption('#policy-choice', 'careful');
  await page.waitForFunction((file) => window.overtake.policy().name === file, CAREFUL_FILE);
  assert.equal(await page.inputValue('#mode'), 'rl', 'picking a policy races in RL');
  await page.waitForFunction(() => location.hash.includes('&policy=careful'));
  const link = await page.evaluate(() => window.overtake.link());
  const cli = (file) => JSON.parse(execFileSync(BIN, ['run', '--link', link, '--policy', file, '--json'],
    { cwd: ROOT, encoding: 'utf8' }));
  const [careful, shipped] = [cli(CAREFUL_FILE), cli(POLICY_FILE)];
  assert.notEqual(careful.digest, shipped.digest, 'the two policies race the default scenario alike');
  await page.evaluate(() => window.overtake.reset());
  const result = await page.evaluate(() => window.overtake.runToEnd());
  assert.deepEqual([result.digest, result.step], [careful.digest, careful.steps]);
  const address = await page.evaluate(() => location.href);
  assert.match(address, /&policy=careful/);
  // The CLI takes the whole address and runs the policy it names.
  const whole = JSON.parse(execFileSync(BIN, ['run', '--link', address, '--json'], { cwd: ROOT, encoding: 'utf8' }));
  assert.equal(whole.digest, careful.digest);
  // The address opened on a fresh page (which starts with E) loads the careful policy first.
  const other = await openPage(env.context, address);
  assert.equal((await policy(other.page)).name, CAREFUL_FILE);
  assert.equal(await other.page.inputValue('#policy-choice'), 'careful');
  assert.equal((await other.page.evaluate(() => window.overtake.runToEnd())).digest, careful.digest);
  // And a link naming the shipped policy brings E back.
  await other.page.evaluate((hash) => { location.hash = hash; }, address.slice(address.indexOf('#')).replace('policy=careful', 'policy=shipped').replace(/&at=\d+/, ''));
  await other.page.waitForFunction((file) => window.overtake.policy().name === file, POLICY_FILE);
  assert.equal(await other.page.inputValue('#policy-choice'), 'shipped');
  assert.equal((await other.page.evaluate(() => window.overtake.runToEnd())).digest, shipped.digest);
  assert.deepEqual([...errors, ...other.errors], []);
  await other.page.close();
  await page.close();
});

test('a shipped policy that fails to load leaves the current one in place', async () => {
  const corrupt = (page) => page.route('**/policies/overtake-rl-careful.safetensors', (route) =>
    route.fulfill({ status: 200, contentType: 'application/octet-stream', body: Buffer.from('not a checkpoint') }));
  const { page, errors } = await openPage(env.context, env.url, corrupt);
  await page.evaluate(() => window.overtake.pause());
  const before = await page.evaluate(() => window.overtake.state());
  await page.selectOption('#policy-choice', 'careful');
  await page.waitForSelector('#error:not([hidden])');
  assert.match(await page.textContent('#error'),
    /^Policy `careful` not loaded, the current one stays: www\/policies\/overtake-rl-careful\.safetensors: corrupt checkpoint/);
  assert.equal(await page.inputValue('#policy-choice'), 'shipped');
  assert.equal((await policy(page)).name, POLICY_FILE);
  assert.equal(await page.inputValue('#mode'), 'rl');
  assert.deepEqual(await page.evaluate(() => window.overtake.state()), before, 'the race is untouched');
  assert.deepEqual(errors, []);
  await page.close();
});

test('a corrupt shipped policy is reported in the page and the race runs in NR', async () => {
  const corrupt = (page) => page.route('**/policies/overtake-rl.safetensors', (route) =>
    route.fulfill({ status: 200, contentType: 'application/octet-stream', body: Buffer.from('not a checkpoint') }));
  const { page, errors } = await openPage(env.context, env.url, corrupt);
  await page.waitForSelector('#policy-error:not([hidden])');
  const text = await page.textContent('#policy-error');
  assert.match(text, /^RL mode unavailable: www\/policies\/overtake-rl\.safetensors: corrupt checkpoint/);
  assert.equal(await page.inputValue('#mode'), 'nr');
  assert.equal(await page.$eval('#mode option[value="rl"]', (o) => o.disabled), true);
  assert.match(await page.evaluate(() => window.overtake.link()), /;mode=nr;/);
  const p = await policy(page);
  assert.deepEqual([p.active, p.library, p.error], [false, [], text]);
  const before = await page.evaluate(() => window.overtake.state());
  await page.waitForTimeout(1000);
  const after = await page.evaluate(() => window.overtake.state());
  assert.ok(after.step > before.step, `the race runs: ${before.step} -> ${after.step}`);
  await page.screenshot({ path: join(SCREENSHOTS, 'rl-mode-corrupt-policy.png') });
  assert.deepEqual(errors, []);
  await page.close();
});

test('loading bad policy bytes while racing in RL keeps the loaded policy, the mode and the race', async () => {
  const { page, errors } = await openPage(env.context, env.url);
  await page.evaluate(() => {
    window.overtake.pause();
    window.overtake.stepOnce();
    window.overtake.stepOnce();
  });
  const before = await page.evaluate(() => window.overtake.state());
  const policyBefore = await page.evaluate(() => window.overtake.policy());
  const result = await page.evaluate(() => window.overtake.loadPolicy([1, 2, 3, 4], 'broken.safetensors'));
  assert.equal(result.ok, false);
  assert.match(result.error, /^broken\.safetensors: corrupt checkpoint/);
  assert.equal(await page.textContent('#policy-error'), `Policy not loaded, the current one stays: ${result.error}`);
  assert.equal(await page.inputValue('#mode'), 'rl');
  const policyAfter = await page.evaluate(() => window.overtake.policy());
  assert.equal(policyAfter.name, policyBefore.name);
  assert.equal(policyAfter.active, true);
  assert.deepEqual(policyAfter.probabilities, policyBefore.probabilities);
  const after = await page.evaluate(() => window.overtake.state());
  assert.equal(after.step, before.step, 'the same race goes on');
  await page.evaluate(() => window.overtake.stepOnce());
  assert.equal((await page.evaluate(() => window.overtake.state())).step, before.step + 1);
  assert.equal((await page.evaluate(() => window.overtake.policy())).active, true, 'still racing in RL');
  // The shipped file loads again: RL is back.
  const bytes = await page.evaluate(async () =>
    Array.from(new Uint8Array(await (await fetch('www/policies/overtake-rl.safetensors')).arrayBuffer())));
  assert.equal((await page.evaluate((b) => window.overtake.loadPolicy(b, 'again.safetensors'), bytes)).ok, true);
  assert.equal(await page.isHidden('#policy-error'), true);
  await page.evaluate(() => window.overtake.setMode('rl'));
  await assertShownChoice(page);
  assert.deepEqual(errors, []);
  await page.close();
});

test('the shield box: named in the address, a link replays behind it as the CLI does, and a bad one is refused', async () => {
  // Scenario 10 of Braking Park's 40-scenario follower campaign (seed 1), cut to 800 m: E runs
  // into the follower at 13.4 s; behind the shield it passes it.
  const scenario = 'v1.t=braking_park;seed=622640357357212692;ego=1136.6270762899526,0,27.190636561975673;' +
    'mode=rl;opp=raceline,43.38473544129769,0.05173290347619908,-;respawn=1;dist=800';
  const { page, errors } = await openPage(env.context, `${env.url}#${scenario}&shield=4`);
  await page.waitForFunction(() => window.overtake.policy().shield_s === 4);
  assert.equal(await page.isChecked('#shield'), true, 'the link turns the box on');
  const shielded = await page.evaluate(() => window.overtake.runToEnd());
  assert.deepEqual([shielded.collision, shielded.overtakes], [false, 1], 'behind the shield E passes');
  const cli = (args) => JSON.parse(execFileSync(BIN, ['run', ...args, '--json'], { cwd: ROOT, encoding: 'utf8' }));
  const address = await page.evaluate(() => location.href);
  assert.match(address, /&shield=4/);
  assert.equal(shielded.digest, cli(['--link', address]).digest, 'page and CLI digests differ behind the shield');
  assert.equal(shielded.digest, cli(['--link', scenario, '--shield', '4']).digest);
  // Off: the choice is the policy's argmax again, and the address no longer names a shield.
  await page.evaluate(() => window.overtake.reset());
  await page.uncheck('#shield');
  await page.waitForFunction(() => !location.hash.includes('shield='));
  assert.equal((await policy(page)).shield_s, null);
  await assertShownChoice(page);
  const bare = await page.evaluate(() => window.overtake.runToEnd());
  assert.equal(bare.collision, true, 'without it E runs into the follower');
  assert.equal(bare.digest, cli(['--link', scenario]).digest);
  // On again, by the box: the same race as the link's.
  await page.evaluate(() => window.overtake.reset());
  await page.check('#shield');
  await page.waitForFunction(() => location.hash.includes('&shield=4'));
  assert.equal((await page.evaluate(() => window.overtake.runToEnd())).digest, shielded.digest);
  // A bad lookahead is named in the banner and the race stays.
  const before = await page.evaluate(() => window.overtake.state());
  await page.evaluate((hash) => { location.hash = hash; }, `#${scenario.replace('dist=800', 'dist=700')}&shield=99`);
  await page.waitForSelector('#error:not([hidden])');
  assert.match(await page.textContent('#error'), /link option `shield`: `99` must be a lookahead in seconds, above 0 and at most 10/);
  assert.deepEqual(await page.evaluate(() => window.overtake.state()), before, 'the race is untouched');
  assert.deepEqual(errors, []);
  await page.close();
});
