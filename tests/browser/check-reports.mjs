// check-reports.mjs - opens each HTML report in headless Chromium (the
// system's, through puppeteer-core; no browser is downloaded) and asserts
// from the rendered DOM (issue 11):
//   - every table row has as many cells as its header row (colspan-aware),
//     and no header cell holds a bare number (a data cell shifted up);
//   - every image has loaded (naturalWidth > 0) and is referenced by a
//     relative path;
//   - at a 1280 px wide viewport no element overflows the page width,
//     except inside a horizontally scrolling table wrapper;
//   - the page has a title, exactly one h1, and headings in order (each at
//     most one level below the one before);
//   - printed (print media, the width of an A4 page less the stylesheet's
//     14 mm margins), no table and no figure is wider than the page;
//   - no number in a table cell is broken across lines ("6.09e-" / "21"),
//     and no rendered text holds a literal "**" (unrendered emphasis);
// and saves a full-page screenshot of each under OUTDIR.
//
//   node check-reports.mjs OUTDIR REPORT.html...
//   node check-reports.mjs --expect-fail OUTDIR FIXTURE.html...
// Exit 0 when every page passes (with --expect-fail: when every page
// fails), 1 otherwise.  CHROMIUM overrides /usr/bin/chromium.
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import puppeteer from 'puppeteer-core';

const WIDTH = 1280;
const PRINT_WIDTH = Math.floor((210 - 2 * 14) / 25.4 * 96);	// A4 less margins, CSS px

function usage() {
	console.error('usage: node check-reports.mjs [--expect-fail] OUTDIR REPORT.html...');
	process.exit(2);
}

// Runs in the page; returns a list of failures (strings).
function inspect(width) {
	const bad = [];
	const where = (el) => {
		const sec = [];
		for (let e = el; e && e !== document.body; e = e.parentElement) {
			if (e.tagName === 'TABLE') {
				const c = e.querySelector('caption');
				sec.push('table "' + (c ? c.textContent.trim() : '(no caption)') + '"');
			}
		}
		return sec.length ? ' in ' + sec.join(' ') : '';
	};
	if (!document.title.trim())
		bad.push('the page has no title');
	const h1 = document.querySelectorAll('h1').length;
	if (h1 !== 1)
		bad.push(`the page has ${h1} h1 elements, not 1`);
	let level = 0;
	for (const h of document.querySelectorAll('h1,h2,h3,h4,h5,h6')) {
		const l = Number(h.tagName[1]);
		if (l > level + 1)
			bad.push(`heading "${h.textContent.trim()}" is h${l} after h${level}`);
		level = l;
	}
	const cells = (tr) => Array.from(tr.cells).reduce((n, c) => n + (c.colSpan || 1), 0);
	document.querySelectorAll('table').forEach((t, ti) => {
		const cap = t.caption ? t.caption.textContent.trim() : `#${ti + 1}`;
		const rows = Array.from(t.rows);
		if (!rows.length) {
			bad.push(`table "${cap}" has no rows`);
			return;
		}
		const head = rows[0], n = cells(head);
		rows.forEach((tr, ri) => {
			if (cells(tr) !== n)
				bad.push(`table "${cap}": row ${ri + 1} has ${cells(tr)} cells, the header ${n}`);
			if (ri > 0 && tr.querySelector('th'))
				bad.push(`table "${cap}": row ${ri + 1} has header cells`);
		});
		for (const th of head.cells)
			if (/^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$/.test(th.textContent.trim()))
				bad.push(`table "${cap}": header cell "${th.textContent.trim()}" is a number (a data cell in the header row)`);
	});
	// a number token of a table cell laid out on more than one line
	const numRe = /[-+]?\d+(\.\d+)?([eE][-+]?\d+)?/g;
	for (const td of document.querySelectorAll('td, th')) {
		const walk = document.createTreeWalker(td, NodeFilter.SHOW_TEXT);
		for (let node = walk.nextNode(); node; node = walk.nextNode()) {
			const text = node.textContent;
			for (const m of text.matchAll(numRe)) {
				if (m[0].length < 2)
					continue;
				const rg = document.createRange();
				rg.setStart(node, m.index);
				rg.setEnd(node, m.index + m[0].length);
				const tops = new Set(Array.from(rg.getClientRects()).map((r) => Math.round(r.top)));
				if (tops.size > 1)
					bad.push(`a table cell breaks the number "${m[0]}" across lines${where(td)}`);
			}
		}
	}
	{
		const walk = document.createTreeWalker(document.body, NodeFilter.SHOW_TEXT);
		for (let node = walk.nextNode(); node; node = walk.nextNode())
			if (node.textContent.includes('**') && !node.parentElement.closest('code, pre'))
				bad.push(`literal "**" in the rendered text: "${node.textContent.trim().slice(0, 60)}"`);
	}
	for (const img of document.images) {
		const src = img.getAttribute('src') || '';
		if (!img.complete || img.naturalWidth === 0)
			bad.push(`image ${src} did not load`);
		if (/^([a-z][a-z0-9+.-]*:|\/)/i.test(src))
			bad.push(`image ${src} is not referenced by a relative path`);
	}
	const pageW = document.documentElement.clientWidth;
	if (pageW > width)
		bad.push(`the page is ${pageW} px wide at a ${width} px viewport`);
	if (document.documentElement.scrollWidth > pageW)
		bad.push(`the page scrolls horizontally (${document.documentElement.scrollWidth} > ${pageW} px)`);
	for (const el of document.body.querySelectorAll('*')) {
		const wrap = el.closest('.table-wrap');
		if (wrap && wrap !== el)
			continue;	// inside a scrolling wrapper: allowed to be wide
		const r = el.getBoundingClientRect();
		if (r.width === 0 && r.height === 0)
			continue;
		if (r.right > pageW + 0.5 || r.left < -0.5)
			bad.push(`<${el.tagName.toLowerCase()}>${where(el)} overflows the page ` +
				 `(${Math.round(r.left)}..${Math.round(r.right)} px of ${pageW})`);
	}
	for (const w of document.querySelectorAll('.table-wrap')) {
		const ov = getComputedStyle(w).overflowX;
		if (w.scrollWidth > w.clientWidth && ov !== 'auto' && ov !== 'scroll')
			bad.push(`a table wrapper is wider than the page and does not scroll`);
	}
	return bad;
}

// Runs in the page under print media; returns a list of failures.
function inspectPrint() {
	const bad = [], w = document.documentElement.clientWidth;
	for (const el of document.querySelectorAll('table, figure, img')) {
		const r = el.getBoundingClientRect();
		if (r.right > w + 0.5) {
			const c = el.tagName === 'TABLE' && el.caption ? ` "${el.caption.textContent.trim()}"` : '';
			bad.push(`printed, <${el.tagName.toLowerCase()}>${c} is ${Math.round(r.right)} px wide, the page ${w}`);
		}
	}
	return bad;
}

async function main() {
	const args = process.argv.slice(2);
	const expectFail = args[0] === '--expect-fail';
	if (expectFail)
		args.shift();
	if (args.length < 2)
		usage();
	const outdir = args.shift();
	fs.mkdirSync(outdir, { recursive: true });
	const userDir = fs.mkdtempSync(path.join(os.tmpdir(), 'emaref-chromium-'));
	const browser = await puppeteer.launch({
		executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
		headless: true,
		userDataDir: userDir,
		args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
		       '--disable-background-networking', '--disable-component-update',
		       '--disable-sync', '--allow-file-access-from-files'],
	});
	let failed = 0;
	try {
		for (const file of args) {
			const page = await browser.newPage();
			await page.setViewport({ width: WIDTH, height: 900 });
			const url = pathToFileURL(path.resolve(file)).href;
			const resp = await page.goto(url, { waitUntil: 'load', timeout: 60000 });
			const bad = resp && !resp.ok() ? [`load failed: ${resp.status()}`] :
				await page.evaluate(inspect, WIDTH);
			if (!bad.length) {
				await page.emulateMediaType('print');
				await page.setViewport({ width: PRINT_WIDTH, height: 1100 });
				bad.push(...await page.evaluate(inspectPrint));
				await page.emulateMediaType('screen');
				await page.setViewport({ width: WIDTH, height: 900 });
			}
			const base = path.basename(path.dirname(path.resolve(file))) + '-' +
				path.basename(file, '.html');
			const shot = path.join(outdir, base + '.png');
			await page.screenshot({ path: shot, fullPage: true });
			await page.screenshot({ path: path.join(outdir, base + '-first-screen.png') });
			if (bad.length) {
				failed++;
				console.log(`FAIL ${file} (${bad.length} problem(s); screenshot ${shot})`);
				for (const b of bad.slice(0, 12))
					console.log('  ' + b);
				if (bad.length > 12)
					console.log(`  ... and ${bad.length - 12} more`);
			} else {
				console.log(`ok   ${file} (screenshot ${shot})`);
			}
			await page.close();
		}
	} finally {
		await browser.close();
		fs.rmSync(userDir, { recursive: true, force: true });
	}
	if (expectFail) {
		if (failed !== args.length) {
			console.log(`expected every page to fail; ${args.length - failed} passed`);
			process.exit(1);
		}
		console.log(`every fixture was caught (${failed} of ${args.length})`);
		process.exit(0);
	}
	process.exit(failed ? 1 : 0);
}

main().catch((e) => {
	console.error(e);
	process.exit(1);
});
